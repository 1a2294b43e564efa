# Helper for include_depth.mi: link 6 of a chain of 64 includes.
$include "d07.inc"
