# Helper for include_depth.mi: link 14 of a chain of 64 includes.
$include "d15.inc"
