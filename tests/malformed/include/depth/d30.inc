# Helper for include_depth.mi: link 30 of a chain of 64 includes.
$include "d31.inc"
