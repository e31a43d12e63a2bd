#pragma once

// Bounds on what a user can ask for, each with the reason it exists. Every one is checked where
// the input is read and rejected with a message naming the key (exit 2); none is applied silently.
namespace ice_ridge_dem::limits
{
/// Steps of one run (scene or punch): 1e10 steps take days even for a single particle, and a
/// count beyond 2^64 would wrap. Reached only through an absurd duration or time step.
constexpr double kMaxRunSteps = 1e10;
/// Coordinates of particles and walls, m: 100 km is far beyond any scene here, and the cell
/// list indexes the scene's extent in cells of a particle diameter with an int per axis.
constexpr double kMaxCoordinateM = 1e5;
/// Smallest particle radius, m (0.1 mm): with the coordinate bound, the cell list's index fits.
constexpr double kMinRadiusM = 1e-4;
/// Largest Young's modulus, Pa: ten times diamond's; larger ones overflow the contact law.
constexpr double kMaxYoungsModulusPa = 1e13;
/// Smallest Young's modulus of a punch keel, Pa (ice: 2.7e9): the packing starts 100 times softer,
/// at a Rayleigh step of its own, and keels of 1e5 Pa and below were measured to go unstable
/// while they were packed (1e6 Pa packs, but not settled).
constexpr double kMinKeelYoungsModulusPa = 1e7;
/// Largest gravity component, m/s^2 (about 100 g).
constexpr double kMaxGravityMps2 = 1e3;
/// Largest component of a constant external force, N (a million times a ridge's punch load).
constexpr double kMaxExternalForceN = 1e12;
/// Largest solver.max_speed_mps, m/s: above the speed of sound in ice (about 3.8 km/s) a DEM
/// run has no meaning.
constexpr double kMaxSpeedLimitMps = 1e4;
/// Default bound on the blocks of a keel (packing.max_blocks raises it): the paper's keel has
/// about 4300, packed in about 30 s on two cores; the time grows at least in proportion.
constexpr long kDefaultMaxKeelBlocks = 2000000;
/// Hard bound of packing.max_blocks (block indices are ints; the repacking pass may add a few
/// times more).
constexpr long kMaxKeelBlocks = 100000000;
/// Blocks of `ridge_dem bench` (as a keel without packing.max_blocks).
constexpr long kMaxBenchParticles = kDefaultMaxKeelBlocks;
/// The indenter's velocity, m/s (run.indenter_velocity_mps, the node's start_punch, ~punch goal
/// and dynamic_reconfigure; punch_config.h, indenterVelocityRange), and the structure's
/// (structure.velocity_mps, and start_punch when the node serves a structure config). The slowest: at 0.1 mm/s the
/// paper keel's 1 m punch is 1e4 s of simulated time, 3.4e7 steps, hours of wall time; a slower
/// one is a run that in practice never ends (start_punch took 5e-324 m/s). The fastest, 1 m/s,
/// is 33 times the paper's 0.03 m/s: beyond it the test is no longer the slow push it models.
constexpr double kMinIndenterVelocityMps = 1e-4;
constexpr double kMaxIndenterVelocityMps = 1.0;
/// Smallest fraction of a stability bound a time step may be (run.time_step_fraction,
/// run.time_step_bond_fraction, a scene's time_step_fraction). The time-step study
/// (docs/time_step_study.md) finds the paper's peak within 1 % from 0.1 to 0.4; at 1e-4 a run
/// costs a thousand times that and resolves nothing more, and 1e-300 made a run of 1e300 steps
/// that was refused naming the velocity.
constexpr double kMinTimeStepFraction = 1e-4;
/// Timed steps of `ridge_dem bench`.
constexpr long kMaxBenchSteps = 1000000000;
/// Rounds of `ridge_dem bench --repeats`.
constexpr long kMaxBenchRepeats = 100;
}  // namespace ice_ridge_dem::limits
