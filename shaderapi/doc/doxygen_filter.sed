# doxygen_filter.sed - Doxygen's INPUT_FILTER for shaderapi/include (sed -E -f this file).
#
# The headers are the specification and are written with plain C comments, which Doxygen does
# not read as documentation. This filter turns them into doc comments on the way in, leaving
# the headers as they are:
#   - the first comment of a file becomes its \file description;
#   - a comment that starts a line documents the declaration after it (/* -> /**);
#   - a comment after code on the same line documents that code (/* -> /**<);
#   - section banners (/* ===...) stay plain comments: they head a group of declarations, not
#     one of them.
#   - a preprocessor word quoted in a comment (`#include`, `#ifdef`) is escaped, or Doxygen
#     takes it for a link request.
# Line numbers are kept (one line in, one line out), so warnings point at the real header line.

# The file's head comment.
1s#^/\*$#/** \\file#

# Banners: leave alone.
/^[[:space:]]*\/\* ?[=-]{4,}/b

# Own-line comments (not already doc comments, not the closing of one).
s#^([[:space:]]*)/\*([^*/]|$)#\1/**\2#

# Trailing comments after code (the line's first character is not a comment's * or /).
s#^([[:space:]]*[^[:space:]*/][^/]*[^[:space:]/])([[:space:]]+)/\*([^*/]|$)#\1\2/**<\3#

# #word in comment text (preprocessor lines themselves start with #).
/^#/!s/([^[:alnum:]\\])#([a-z])/\1\\#\2/g
