# Helper for include_depth.mi: link 25 of a chain of 64 includes.
$include "d26.inc"
