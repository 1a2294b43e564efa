# Helper for include_depth.mi: link 15 of a chain of 64 includes.
$include "d16.inc"
