# Helper for include_depth.mi: link 55 of a chain of 64 includes.
$include "d56.inc"
