# Simulation status, about once per second of wall time.
Header header
string phase                # packing | ready | running | paused | done | stopped | failed
string message              # why the phase is what it is (e.g. the instability message)
uint32 run_id
float64 sim_time_s          # of the current run
uint64 step
float64 time_step_s
float64 real_time_factor    # simulated over wall time, over the last status interval
uint32 particle_count
uint32 bond_count           # bonds remaining
float64 target_real_time_factor  # ~real_time_factor: 0 runs as fast as possible, r > 0 paces to r x wall time
