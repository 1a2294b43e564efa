# Helper for include_depth.mi: link 38 of a chain of 64 includes.
$include "d39.inc"
