# Helper for include_depth.mi: link 44 of a chain of 64 includes.
$include "d45.inc"
