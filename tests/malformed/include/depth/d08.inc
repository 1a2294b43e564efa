# Helper for include_depth.mi: link 8 of a chain of 64 includes.
$include "d09.inc"
