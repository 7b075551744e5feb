# Sourced by the bench/plan scripts whose part defaults to a generated height-field block.
# heightfield_part PART N DIR: prints PART, or when PART is empty writes the block of
# heightfield.py N (4 N^2 + 8 N faces) to DIR/heightfieldN.ply and prints that path.
heightfield_part() {
  if [[ -n "$1" ]]; then
    echo "$1"
    return
  fi
  local out="$3/heightfield$2.ply"
  /usr/bin/python3 bench/plan/heightfield.py "$out" "$2" >/dev/null
  echo "$out"
}
