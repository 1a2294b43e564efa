# Helper for include_depth.mi: link 10 of a chain of 64 includes.
$include "d11.inc"
