# Helper for include_depth.mi: link 22 of a chain of 64 includes.
$include "d23.inc"
