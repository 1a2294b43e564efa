# Helper for include_depth.mi: link 32 of a chain of 64 includes.
$include "d33.inc"
