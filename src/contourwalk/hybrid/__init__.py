"""The hybrid loop of eq. (4): the compiled flow, the guard, the reset, the fault monitor, the log, the support."""
