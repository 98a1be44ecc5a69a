#!/usr/bin/env python3
"""Opens a warped VRT of `rfm ortho -of VRT` in QGIS (headless) and renders it.

    QT_QPA_PLATFORM=offscreen GDAL_DRIVER_PATH=build/gdalplugins \\
        python3 tests/qgis_render.py [--gray] ORTHO.vrt OUT.png [REFERENCE.tif]

QGIS reads the VRT through GDAL, which needs the plugin gdal_RFM.so for the
RFMTransformer. The script fails (exit 1) when the layer is not valid, when
the rendering is blank, or, given REFERENCE (the same ortho as a GeoTIFF),
when the pixel values QGIS reads differ from it. With --gray (a Byte band 1)
the layer is drawn with QGIS's single-band gray renderer without contrast
enhancement, so a rendered pixel's gray level is the band value, and every
rendered pixel where REFERENCE is not 0 is compared with REFERENCE (the
VRT's pixels must be square, as QGIS draws them, for a one-for-one
rendering). Prints
"rendered ..." on success.
"""
import os
import sys

os.environ.setdefault("QT_QPA_PLATFORM", "offscreen")

from qgis.core import (QgsApplication, QgsMapRendererParallelJob, QgsMapSettings,  # noqa: E402
                       QgsRasterLayer, QgsSingleBandGrayRenderer)
from qgis.PyQt.QtCore import QSize  # noqa: E402
from qgis.PyQt.QtGui import QColor  # noqa: E402


def compare_rendered_gray(image, reference_path):
    """Rendered gray levels against band 1 of REFERENCE where it is not 0.
    Returns (compared, differing, largest difference)."""
    import numpy as np
    from osgeo import gdal
    from qgis.PyQt.QtGui import QImage
    ref_ds = gdal.Open(reference_path)
    ref = ref_ds.GetRasterBand(1).ReadAsArray().astype(np.int32)
    argb = image.convertToFormat(QImage.Format_ARGB32)
    w, h = argb.width(), argb.height()
    bits = argb.constBits()
    bits.setsize(argb.sizeInBytes())
    # Format_ARGB32 is 0xAARRGGBB per pixel: B, G, R, A in memory (little endian).
    px = np.frombuffer(bits, np.uint8).reshape(h, argb.bytesPerLine())[:, :4 * w]
    px = px.reshape(h, w, 4).astype(np.int32)
    b, g, r, a = px[..., 0], px[..., 1], px[..., 2], px[..., 3]
    valid = ref[:h, :w] != 0
    # Not drawn (transparent) or not gray: the background shows through.
    undrawn = valid & ((a != 255) | (r != g) | (g != b))
    drawn = valid & ~undrawn
    diff = np.abs(r - ref[:h, :w])
    differ = int(undrawn.sum() + (drawn & (diff != 0)).sum())
    largest = 255 if undrawn.any() else int(diff[drawn].max(initial=0))
    return int(drawn.sum()), differ, largest


def main(argv):
    gray = "--gray" in argv
    argv = [a for a in argv if a != "--gray"]
    if len(argv) not in (3, 4) or (gray and len(argv) != 4):
        print(__doc__, file=sys.stderr)
        return 2
    vrt, png = argv[1], argv[2]
    QgsApplication.setPrefixPath("/usr", True)
    app = QgsApplication([], False)
    app.initQgis()
    try:
        layer = QgsRasterLayer(vrt, "ortho", "gdal")
        if not layer.isValid():
            print(f"{vrt}: QGIS cannot open it: {layer.error().summary()}", file=sys.stderr)
            return 1
        w, h = layer.width(), layer.height()
        if gray:
            # No contrast enhancement: gray level = band value (Byte).
            layer.setRenderer(QgsSingleBandGrayRenderer(layer.dataProvider(), 1))
        settings = QgsMapSettings()
        settings.setLayers([layer])
        settings.setDestinationCrs(layer.crs())
        settings.setExtent(layer.extent())
        settings.setOutputSize(QSize(w, h))
        settings.setBackgroundColor(QColor(255, 0, 255))
        job = QgsMapRendererParallelJob(settings)
        job.start()
        job.waitForFinished()
        image = job.renderedImage()
        if not image.save(png, "PNG"):
            print(f"{png}: cannot write the PNG", file=sys.stderr)
            return 1
        # Not blank: most pixels are neither the background nor black.
        painted = 0
        for y in range(0, image.height(), 5):
            for x in range(0, image.width(), 5):
                c = image.pixelColor(x, y)
                painted += (c.red(), c.green(), c.blue()) not in ((255, 0, 255), (0, 0, 0))
        total = len(range(0, image.height(), 5)) * len(range(0, image.width(), 5))
        if painted < total // 3:
            print(f"{png}: the rendering is blank ({painted} of {total} samples painted)",
                  file=sys.stderr)
            return 1
        if gray:
            # QgsMapSettings draws square pixels: only then is the rendering
            # the layer's pixels one for one.
            px, py = layer.rasterUnitsPerPixelX(), layer.rasterUnitsPerPixelY()
            if abs(px - py) > 1e-9 * max(px, py):
                print(f"{vrt}: pixels are not square ({px} x {py}); --gray compares a rendering "
                      "one for one only with square pixels", file=sys.stderr)
                return 1
            compared, differ, largest = compare_rendered_gray(image, argv[3])
            if differ or compared < (w * h) // 10:
                print(f"{png}: {differ} rendered pixels differ from {argv[3]} (largest "
                      f"{largest} gray levels) of {compared} compared", file=sys.stderr)
                return 1
            print(f"rendered gray levels equal {argv[3]} at {compared} pixels")
        if len(argv) == 4:
            from osgeo import gdal
            ref_ds = gdal.Open(argv[3])  # kept alive while its band is read
            ref = ref_ds.GetRasterBand(1).ReadAsArray()
            block = layer.dataProvider().block(1, layer.extent(), w, h)
            differ = sum(1 for y in range(0, h, 3) for x in range(0, w, 3)
                         if block.value(y, x) != ref[y, x])
            if differ:
                print(f"{vrt}: {differ} sampled pixels differ from {argv[3]}", file=sys.stderr)
                return 1
        print(f"rendered {vrt} ({w} x {h}) to {png}: {painted} of {total} samples painted")
        return 0
    finally:
        # No app.exitQgis(): QGIS 3.22 crashes in it after a headless render;
        # the process ends with os._exit below.
        pass


if __name__ == "__main__":
    code = main(sys.argv)
    sys.stdout.flush()
    sys.stderr.flush()
    # QGIS 3.22's Python bindings may crash while tearing down; the result is
    # already written and printed.
    os._exit(code)
