# Helper for include_depth.mi: link 62 of a chain of 64 includes.
$include "d63.inc"
