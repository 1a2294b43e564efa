# Helper for include_depth.mi: link 36 of a chain of 64 includes.
$include "d37.inc"
