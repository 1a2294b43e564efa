# Helper for include_depth.mi: link 5 of a chain of 64 includes.
$include "d06.inc"
