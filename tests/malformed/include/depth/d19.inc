# Helper for include_depth.mi: link 19 of a chain of 64 includes.
$include "d20.inc"
