# Helper for include_depth.mi: link 39 of a chain of 64 includes.
$include "d40.inc"
