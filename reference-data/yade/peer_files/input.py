# YADE 2023.02a: reads a caking-packing packing and writes it back with its own writer.
#
# Template of `cargo xtask reference` (case yade/peer_files). The xtask writes the packing
# with caking-packing's YADE exporter (packing.txt, SI, periodic on every axis), fills FILE
# and runs `yade -n -j1 -x input.py`. The script runs the export's periodic-cell line (the
# Python after its `# yade: ` prefix) as it is written, loads the spheres with ymport.text
# and writes them with export.text (6 significant digits, YADE's format). caking then loads
# the result as a scene (validation/tests/peer_files.rs).
from yade import export, ymport

FILE = "packing.txt"
PREFIX = "# yade: "
cell = [line[len(PREFIX):] for line in open(FILE) if line.startswith(PREFIX)]
assert len(cell) == 1, "the export has one periodic-cell line"
exec(cell[0])
assert O.periodic
O.bodies.append(ymport.text(FILE))
export.text("peer.txt")
with open("cell.txt", "w") as f:
    f.write("%.17g %.17g %.17g\n" % (O.cell.hSize[0, 0], O.cell.hSize[1, 1], O.cell.hSize[2, 2]))
