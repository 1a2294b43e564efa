# Helper for include_depth.mi: link 1 of a chain of 64 includes.
$include "d02.inc"
