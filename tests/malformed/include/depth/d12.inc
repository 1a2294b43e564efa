# Helper for include_depth.mi: link 12 of a chain of 64 includes.
$include "d13.inc"
