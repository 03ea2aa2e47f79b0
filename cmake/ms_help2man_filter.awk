# Turns the usage block of a mobshift --help text into the shape help2man reads as
# the SYNOPSIS (cmake/ms_cli_docs.cmake): "Usage: PROG ..." with each further usage on
# an "  or: PROG ..." line and wrapped lines joined. The rest passes unchanged.
BEGIN { in_usage = 1; line = "" }
in_usage && /^$/ { in_usage = 0 }
in_usage && NR == 1 { sub(/^usage:/, "Usage:"); line = $0; next }
in_usage && /^ +\[/ { sub(/^ +/, " "); line = line $0; next }
in_usage && /^ +[^ ]/ { print line; sub(/^ +/, "  or: "); line = $0; next }
{
  if (line != "") { print line; line = "" }
  print
}
END { if (line != "") print line }
