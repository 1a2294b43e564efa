# lives beside the including case, not in the include folder
shader "from_local" "inc_decl" ("k" 6)
