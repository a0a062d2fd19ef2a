#!/usr/bin/python3
"""Wraps a PNG in a one-page PDF of the same pixel size (at DPI, default 300), for figures
rendered by ParaView.

usage: png_to_pdf.py IN.png OUT.pdf [--dpi DPI] [--title TEXT]

ParaView's own PDF export (ExportView through gl2ps) was tried for Fig. 1 and not used: the file
it writes refers to graphics states it never defines (poppler reports "ExtGState 'GS10' is
unknown" for each of ~1800 of them) and stores the rasterized spheres uncompressed (7.6 MB).
Here the picture is embedded as it is, losslessly compressed, through Debian's matplotlib.
"""
import argparse

import matplotlib

matplotlib.use("Agg")
import matplotlib.image as mpimg  # noqa: E402
import matplotlib.pyplot as plt  # noqa: E402

from atomic_outputs import Outputs  # noqa: E402

parser = argparse.ArgumentParser()
parser.add_argument("png")
parser.add_argument("pdf")
parser.add_argument("--dpi", type=float, default=300.0, help="sets the page size: pixels / DPI inches")
parser.add_argument("--title", help="PDF metadata title")
args = parser.parse_args()

image = mpimg.imread(args.png)
height, width = image.shape[:2]
figure = plt.figure(figsize=(width / args.dpi, height / args.dpi), dpi=args.dpi)
# figimage places the pixels one to one on a figure of the same pixel size: no resampling.
figure.figimage(image, xo=0, yo=0, origin="upper")
# Written to a temporary name and renamed, so a failed run leaves no half-written file.
with Outputs(target=args.pdf) as outputs:
    figure.savefig(outputs.part(args.pdf), format="pdf", dpi=args.dpi,
                   metadata={"Title": args.title} if args.title else None)
print(f"wrote {args.pdf} ({width} x {height} px, {width / args.dpi:.2f} x {height / args.dpi:.2f} in)")
