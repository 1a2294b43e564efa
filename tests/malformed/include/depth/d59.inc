# Helper for include_depth.mi: link 59 of a chain of 64 includes.
$include "d60.inc"
