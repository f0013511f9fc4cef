# awk -F, -f check_loads.awk history.csv: each canopy's line load (canopy_a_line_tension_lbf,
# canopy_b_line_tension_lbf) adds up to the line tension at the confluence point, row by row,
# to 1e-5 (a row's line tension between steps is interpolated, its loads are not); the two
# identical canopies carry equal shares. Exits 1 when not.
NR == 1 {
  for (i = 1; i <= NF; ++i) column[$i] = i
  if (!("canopy_a_line_tension_lbf" in column) || !("canopy_b_line_tension_lbf" in column) || !("line_tension_lbf" in column)) {
    print "history.csv lacks a canopy's line tension column"; failed = 1; exit 1
  }
  next
}
{
  a = $column["canopy_a_line_tension_lbf"]; b = $column["canopy_b_line_tension_lbf"]; t = $column["line_tension_lbf"]
  if ((a + b - t) ^ 2 > (1e-5 * t) ^ 2) { printf "row %d: %g + %g != %g\n", NR - 1, a, b, t; bad++ }
  if ((a - b) ^ 2 > (1e-9 * t) ^ 2) { printf "row %d: unequal shares %g, %g\n", NR - 1, a, b; bad++ }
  rows++
}
END {
  if (failed) exit 1
  printf "%d rows: the canopies' loads make the line tension\n", rows
  exit bad > 0 || rows == 0
}
