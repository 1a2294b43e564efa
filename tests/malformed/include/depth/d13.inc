# Helper for include_depth.mi: link 13 of a chain of 64 includes.
$include "d14.inc"
