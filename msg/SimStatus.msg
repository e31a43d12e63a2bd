# Simulation status, about once per second of wall time.
# The phases (a string constant takes the rest of its line: the comments stand above):
# packing: building the keel (at start and after ~reset); ready: packed and bonded, start_punch (or
# ~step) starts a run; paused: ~pause true, or a run held for ~step; done: the run reached its end;
# stopped: by ~stop_punch, a new ~punch goal, ~reset or a shutdown; failed: the run went unstable.
string PHASE_PACKING=packing
string PHASE_READY=ready
string PHASE_RUNNING=running
string PHASE_PAUSED=paused
string PHASE_DONE=done
string PHASE_STOPPED=stopped
string PHASE_FAILED=failed
Header header
string phase                # one of the PHASE_ constants
string message              # why the phase is what it is (e.g. the instability message)
uint32 run_id
float64 sim_time_s          # of the current run
uint64 step
float64 time_step_s
float64 real_time_factor    # simulated over wall time, over the last status interval
uint32 particle_count
uint32 bond_count           # bonds remaining
float64 target_real_time_factor  # ~real_time_factor: 0 runs as fast as possible, r > 0 paces to r x wall time
