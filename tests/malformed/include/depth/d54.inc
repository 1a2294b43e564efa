# Helper for include_depth.mi: link 54 of a chain of 64 includes.
$include "d55.inc"
