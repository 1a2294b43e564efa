# Helper for include_depth.mi: link 9 of a chain of 64 includes.
$include "d10.inc"
