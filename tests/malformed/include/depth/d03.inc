# Helper for include_depth.mi: link 3 of a chain of 64 includes.
$include "d04.inc"
