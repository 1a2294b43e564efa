# Helper for include_depth.mi: link 31 of a chain of 64 includes.
$include "d32.inc"
