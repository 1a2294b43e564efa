# Helper for include_depth.mi: link 16 of a chain of 64 includes.
$include "d17.inc"
