# Helper for include_depth.mi: link 37 of a chain of 64 includes.
$include "d38.inc"
