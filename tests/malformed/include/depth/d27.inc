# Helper for include_depth.mi: link 27 of a chain of 64 includes.
$include "d28.inc"
