# Helper for include_depth.mi: link 58 of a chain of 64 includes.
$include "d59.inc"
