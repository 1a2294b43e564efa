# Helper for include_depth.mi: link 2 of a chain of 64 includes.
$include "d03.inc"
