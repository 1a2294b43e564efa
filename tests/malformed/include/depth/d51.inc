# Helper for include_depth.mi: link 51 of a chain of 64 includes.
$include "d52.inc"
