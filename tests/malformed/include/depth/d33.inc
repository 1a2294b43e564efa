# Helper for include_depth.mi: link 33 of a chain of 64 includes.
$include "d34.inc"
