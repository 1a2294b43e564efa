# Helper for include_depth.mi: link 11 of a chain of 64 includes.
$include "d12.inc"
