# Helper for include_depth.mi: link 61 of a chain of 64 includes.
$include "d62.inc"
