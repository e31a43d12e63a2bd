# Freeze-bond counts of the current run.
Header header
uint32 intact
uint32 softening
uint32 broken
uint32 broken_since_last      # broken since the previous message
float64 max_utilisation       # largest damage D of the remaining bonds, in [0, 1)
