# Helper for include_depth.mi: link 52 of a chain of 64 includes.
$include "d53.inc"
