# Indenter force of a punch run, sampled at a fixed simulation-time interval.
Header header            # stamp: simulation time
uint32 run_id
string phase             # ready | running | paused | done | stopped | failed
float64 displacement_m   # indenter travel, downward positive
float64 velocity_mps     # indenter velocity, downward positive
float64 force_n          # vertical resultant of contact and bond loads of the blocks on it, up positive
float64 peak_force_n     # largest force of every step since the previous message (no peak lost to sampling)
uint32 bonds_broken
