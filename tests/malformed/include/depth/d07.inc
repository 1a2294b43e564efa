# Helper for include_depth.mi: link 7 of a chain of 64 includes.
$include "d08.inc"
