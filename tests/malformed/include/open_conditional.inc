# Helper for include_unterminated_conditional.mi: an $ifdef left open.
$ifndef "x"
options "opt" end options
