# Helper for include_depth.mi: link 4 of a chain of 64 includes.
$include "d05.inc"
