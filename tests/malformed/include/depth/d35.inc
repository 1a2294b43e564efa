# Helper for include_depth.mi: link 35 of a chain of 64 includes.
$include "d36.inc"
