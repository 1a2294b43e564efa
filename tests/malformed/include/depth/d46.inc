# Helper for include_depth.mi: link 46 of a chain of 64 includes.
$include "d47.inc"
