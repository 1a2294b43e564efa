# Helper for include_depth.mi: link 64 of a chain of 64 includes.
