"""rfm: exact, fast Rational Function Models (RPC) for Python scripts.

A thin layer over the rfm core library (the same code as the ``rfm`` command)::

    >>> import rfm
    >>> m = rfm.read("md_dg.RPB")              # any source `rfm info` reads
    >>> m.project(12.5798, 41.8791, 95)        # (col, row), GDAL pixel convention
    >>> lon, lat, h = m.localize(col, row, h=95)   # numpy arrays of any shape

Arrays broadcast like numpy's ufuncs and come back as float64 of the
broadcast shape; a point that cannot be computed is NaN (ask for
``return_status=True`` to get why). Heavy calls release the GIL, so a
``concurrent.futures.ThreadPoolExecutor`` over scenes or over chunks of
points scales with the cores. Errors are :class:`rfm.Error` subclasses that
say their kind (:mod:`rfm.errors`). See docs/python.md.
"""

from __future__ import annotations

import json
import os
from typing import Any, Callable, Dict, Iterable, Optional, Sequence, Tuple, Union

import numpy as np

from . import _rfm
from .errors import (Error, InvalidContentError, InvalidInputError, IoError, NotAModelError,
                     NumericalError, UnsupportedError, UsageError)

__version__ = _rfm.__version__

#: Status codes of :meth:`Model.localize` at given heights (index = code; 0 = converged).
INVERSE_STATUS: Tuple[str, ...] = tuple(_rfm.INVERSE_STATUS)
#: Status codes of :meth:`Model.localize` on a DEM (index = code; 0 = converged).
INTERSECTION_STATUS: Tuple[str, ...] = tuple(_rfm.INTERSECTION_STATUS)
#: The status of a failed point of a model GDAL's RPC cannot hold (affine
#: correction, ground CRS): its transformer gives no finer reason.
FAILED_STATUS: int = int(_rfm.FAILED_STATUS)

PathLike = Union[str, "os.PathLike[str]"]
ArrayLike = Any

__all__ = [
    "Model", "read", "fit_sensor", "fit_gcps", "refine", "ortho", "Result",
    "Error", "UsageError", "NotAModelError", "InvalidContentError", "InvalidInputError",
    "UnsupportedError", "IoError", "NumericalError",
    "INVERSE_STATUS", "INTERSECTION_STATUS", "FAILED_STATUS", "__version__",
]


def _path(p: PathLike) -> str:
    return os.fspath(p)


def _arrays(*values: ArrayLike) -> Tuple[Tuple[int, ...], bool, list]:
    """Broadcasts the inputs; returns the shape, whether all were scalars, and
    1-D contiguous float64 copies for the native layer."""
    arrays = [np.asarray(v, dtype=np.float64) for v in values]
    scalar = all(a.ndim == 0 for a in arrays)
    try:
        b = np.broadcast_arrays(*arrays)
    except ValueError as e:
        raise UsageError(f"the coordinate arrays do not broadcast: {e}", kind="usage") from None
    shape = b[0].shape
    return shape, scalar, [np.ascontiguousarray(a).reshape(-1) for a in b]


def _shaped(shape, scalar, *arrays):
    if scalar:
        return tuple(a.reshape(())[()].item() for a in arrays)
    return tuple(a.reshape(shape) for a in arrays)


def _outputs_of(out, shape):
    """The two arrays of ``out=``, checked: float64, C-contiguous, writable,
    of the broadcast shape (a reshape of them is then a view)."""
    try:
        a, b = out
    except (TypeError, ValueError):
        raise UsageError("out must be a pair of arrays (col, row)", kind="usage",
                         key="out") from None
    for o in (a, b):
        if not (isinstance(o, np.ndarray) and o.dtype == np.float64 and o.shape == shape
                and o.flags.c_contiguous and o.flags.writeable):
            raise UsageError(f"out: expected writable C-contiguous float64 arrays of shape "
                             f"{shape}", kind="usage", key="out")
    if np.shares_memory(a, b):
        raise UsageError("out: col and row must not share memory", kind="usage", key="out")
    return a, b


class Model:
    """A Rational Function Model (RPC00B, or an rfm JSON model with an affine
    correction, ground CRS or fitted inverse).

    Create one with :func:`rfm.read`, :meth:`Model.from_gdal_metadata` or a fit.
    """

    __slots__ = ("_m",)

    def __init__(self, native: "_rfm.Model"):
        self._m = native

    # -- reading and writing -------------------------------------------------
    @classmethod
    def read(cls, path: PathLike) -> "Model":
        """See :func:`rfm.read`."""
        return cls(_rfm.Model.read(_path(path)))

    @classmethod
    def from_gdal_metadata(cls, metadata: Dict[str, str], name: str = "GDAL RPC metadata") -> "Model":
        """A model from the dict GDAL's ``ds.GetMetadata("RPC")`` returns.

        Values may carry unit suffixes ("+003754.00 pixels"); keys are matched
        case-insensitively. ``name`` names the source in errors. Raises
        :class:`InvalidContentError` naming the key that is missing or wrong.

        >>> from osgeo import gdal
        >>> m = rfm.Model.from_gdal_metadata(gdal.Open("img.tif").GetMetadata("RPC"))
        """
        return cls(_rfm.Model.from_gdal_metadata(dict(metadata), name))

    @classmethod
    def from_json(cls, text: str, name: str = "JSON text") -> "Model":
        """A model from rfm's JSON text (docs/model-json.md), e.g. :meth:`to_json`'s."""
        return cls(_rfm.Model.from_json(text, name))

    def to_json(self) -> str:
        """The text :meth:`write` writes to NAME.json: everything the model holds.

        Models also pickle (through this text, with their source path), so they
        can go to a ``ProcessPoolExecutor`` or a Dask cluster.
        """
        return self._m.to_json()

    def to_gdal_metadata(self) -> Dict[str, str]:
        """The dict ``ds.SetMetadata(md, "RPC")`` takes (numbers round-trip exactly).

        Raises :class:`UnsupportedError` for a model GDAL's RPC cannot hold
        (affine correction, ground CRS): write that one as .json.
        """
        return dict(self._m.to_gdal_metadata())

    def write(self, path: PathLike, format: Optional[str] = None, overwrite: bool = False) -> None:
        """Writes the model; the format follows the name: NAME.RPB, NAME_RPC.TXT, NAME.json.

        ``format`` ("RPB", "RPC_TXT", "JSON"), when given, must be the one the
        name implies (a check, not a conversion). The file is written to a
        temporary file and renamed; an existing file is replaced only with
        ``overwrite=True`` (else :class:`IoError`).
        """
        path = _path(path)
        if format is not None:
            implied = self._m.format_for(path)
            if format.replace("-", "_").upper() != implied.upper():
                raise UsageError(f"{path}: the name implies format {implied}, not {format}; "
                                 "rename the file (.RPB, _RPC.TXT, .json)", kind="usage",
                                 file=path, key="format")
        self._m.write(path, overwrite)

    # -- description ---------------------------------------------------------
    def info(self) -> Dict[str, Any]:
        """The same dict as ``rfm info --json``: variant, normalization,
        domains, footprint, ERR_BIAS/ERR_RAND, source and warnings."""
        return json.loads(self._m.info_json())

    def __str__(self) -> str:
        return self._m.info_text()

    def __repr__(self) -> str:
        src = self.source_path or "<memory>"
        return (f"<rfm.Model order {self.order} {self.denominator} from {src}"
                f" ({self.source_format or 'fitted'})>")

    def footprint(self, heights: Optional[Union[float, Sequence[float]]] = None) -> Dict[str, Any]:
        """The image's outline on the ground as a GeoJSON FeatureCollection:
        ``rfm info --geojson``.

        One polygon per height (metres above the WGS84 ellipsoid; default: the
        lowest and highest height of the domain) through the image's corners
        (the raster's size when the model was read from it, else the image
        validity or normalization box), cut at the antimeridian. Raises
        :class:`UnsupportedError` for a model with a ground CRS.
        """
        if heights is not None:
            heights = [float(h) for h in np.atleast_1d(np.asarray(heights, dtype=np.float64))]
        return json.loads(self._m.footprint_geojson(heights))

    # -- evaluation ----------------------------------------------------------
    def project(self, lon: ArrayLike, lat: ArrayLike, h: ArrayLike, return_status: bool = False,
                out: Optional[Tuple[np.ndarray, np.ndarray]] = None):
        """Ground -> image: ``(col, row)`` in GDAL's pixel convention ((0,0) =
        top-left corner of the image), the numbers of ``rfm eval`` and
        ``gdaltransform -rpc -i``.

        lon, lat (degrees) and h (metres above the WGS84 ellipsoid) broadcast;
        the results have the broadcast shape (floats for scalar inputs). A
        point where a denominator is zero is NaN; with ``return_status`` a
        third array says 0 (computed) or 1 (failed).

        ``out=(col, row)``: two C-contiguous float64 arrays of the broadcast
        shape that receive the results (and are returned), as numpy's
        ``out=``; calls in a loop then allocate nothing.

        >>> col, row = m.project(lon_grid, lat_grid, 95.0)
        >>> m.project(lon, lat, h, out=(col, row))
        """
        shape, scalar, (x, y, z) = _arrays(lon, lat, h)
        if out is None:
            col, row, status = self._m.project(x, y, z, return_status)
        else:
            oc, orow = _outputs_of(out, shape)
            _, _, status = self._m.project(x, y, z, return_status, oc.reshape(-1),
                                           orow.reshape(-1))
            return (out[0], out[1], status.reshape(shape)) if return_status else \
                (out[0], out[1])
        out = _shaped(shape, scalar, col, row, status) if return_status else \
            _shaped(shape, scalar, col, row)
        return out

    def localize(self, col: ArrayLike, row: ArrayLike, h: Optional[ArrayLike] = None,
                 dem: Optional[PathLike] = None, return_status: bool = False, **dem_options):
        """Image -> ground: ``(lon, lat, h)`` for image points (GDAL pixel convention).

        Give ``h`` (metres above the WGS84 ellipsoid; broadcasts with col and
        row) or ``dem`` (any GDAL raster of heights; the line of sight is
        intersected with it, as ``rfm eval --inverse --dem``). ``dem_options``
        are those of rfm's DEM reader: ``interpolation`` ("bilinear",
        "cubic"), ``fallback_height``, ``assume_ellipsoidal``,
        ``vertical_crs``, ``band``. Failed points are NaN; with
        ``return_status`` a fourth array of codes: :data:`INVERSE_STATUS`
        (at heights) or :data:`INTERSECTION_STATUS` (on a DEM), 0 = converged,
        :data:`FAILED_STATUS` for models GDAL's RPC cannot hold.

        >>> lon, lat, h = m.localize(cols, rows, dem="dem.tif")
        """
        if (h is None) == (dem is None):
            raise UsageError("give h (heights) or dem (a DEM path), not both and not neither",
                             kind="usage", key="h")
        if dem is not None:
            shape, scalar, (c, r) = _arrays(col, row)
            opts = _rfm.DemOptions()
            _apply(opts, dem_options, "localize")
            lon, lat, hz, status = self._m.localize_on_dem(c, r, _path(dem), opts)
        else:
            if dem_options:
                raise UsageError(f"DEM options {sorted(dem_options)} go with dem=", kind="usage")
            shape, scalar, (c, r, z) = _arrays(col, row, h)
            lon, lat, hz, status = self._m.localize(c, r, z)
        if return_status:
            return _shaped(shape, scalar, lon, lat, hz, status)
        return _shaped(shape, scalar, lon, lat, hz)

    # -- properties ----------------------------------------------------------
    @property
    def order(self) -> int:
        """Highest total degree (1..3) of the non-zero coefficients."""
        return self._m.order

    @property
    def denominator(self) -> str:
        """"separate", "common" or "none" (from the coefficients)."""
        return self._m.denominator

    @property
    def is_plain_rpc00b(self) -> bool:
        """Whether GDAL's RPC holds the model exactly (no affine correction, no ground CRS)."""
        return self._m.is_plain_rpc00b

    @property
    def source_path(self) -> str:
        return self._m.source_path

    @property
    def source_format(self) -> str:
        return self._m.source_format

    @property
    def err_bias(self) -> float:
        """ERR_BIAS, metres per horizontal axis; -1 when unknown."""
        return self._m.err_bias

    @property
    def err_rand(self) -> float:
        """ERR_RAND, metres per horizontal axis; -1 when unknown."""
        return self._m.err_rand

    @property
    def image_domain(self) -> Tuple[float, float, float, float]:
        """(min_col, min_row, max_col, max_row), GDAL pixel convention."""
        return tuple(self._m.image_domain)

    @property
    def ground_domain(self) -> Tuple[float, float, float, float, float, float]:
        """(min_lon, min_lat, min_h, max_lon, max_lat, max_h)."""
        return tuple(self._m.ground_domain)


def read(path: PathLike) -> Model:
    """Reads a model from any source ``rfm info`` reads.

    A standalone .RPB, *_RPC.TXT, KOMPSAT/EROS .rpc, ALOS RPC-*.txt, DIMAP
    RPC_*.XML, DigitalGlobe .XML, an rfm .json, any GDAL dataset with RPC
    metadata (GeoTIFF, NITF, .aux.xml, VRT), or a GDAL virtual path
    (/vsizip/a.zip/x.RPB, /vsicurl/...). Raises :class:`NotAModelError` for a
    file in none of these formats, :class:`InvalidContentError` for a broken
    one (``e.file``, ``e.line``, ``e.key`` say where), :class:`IoError` when it
    cannot be read.
    """
    return Model.read(path)


class Result(tuple):
    """``(model, report)``: unpacks as a pair; ``warnings`` and (refine)
    ``standard`` ride along as attributes."""

    def __new__(cls, model, report, **extra):
        self = super().__new__(cls, (model, report))
        for k, v in extra.items():
            setattr(self, k, v)
        return self

    @property
    def model(self) -> Model:
        return self[0]

    @property
    def report(self) -> Dict[str, Any]:
        return self[1]


def _option_targets(obj):
    """obj and the option structs nested in it, depth first."""
    yield obj
    for name in dir(obj):
        if name.startswith("_"):
            continue
        value = getattr(obj, name)
        if type(value).__module__ == _rfm.__name__ and not callable(value):
            yield from _option_targets(value)


def _apply(options, kwargs: Dict[str, Any], what: str) -> None:
    """Sets each keyword on the first option struct (options or one nested
    in it) that has a field of that name: the library's option structs,
    bound field by field, are the whole keyword vocabulary."""
    targets = list(_option_targets(options))
    for key, value in kwargs.items():
        for t in targets:
            if key in dir(t) and not key.startswith("_"):
                if isinstance(value, os.PathLike):
                    value = os.fspath(value)
                try:
                    setattr(t, key, value)
                except TypeError as e:
                    raise UsageError(f"{what}: {key}={value!r}: {e}", kind="usage",
                                     key=key) from None
                break
        else:
            known = sorted({n for t in targets for n in dir(t) if not n.startswith("_")
                            and not callable(getattr(t, n))})
            raise UsageError(f"{what}: unknown option {key!r}; options: {', '.join(known)}",
                             kind="usage", key=key)


def _as_list(v) -> list:
    if v is None:
        return []
    if isinstance(v, (str, os.PathLike)):
        return [os.fspath(v)]
    return [os.fspath(x) for x in v]


def _outputs(kwargs) -> None:
    if "output" in kwargs:
        kwargs["outputs"] = kwargs.pop("output")
    if "outputs" in kwargs:
        kwargs["outputs"] = _as_list(kwargs["outputs"])


def fit_sensor(model: PathLike, progress: Optional[Callable[[float, str], Any]] = None,
               **options):
    """Fits an RFM to a rigorous sensor model (``rfm fit --model``).

    ``model`` is any file ``rfm fit --model`` reads (rfm JSON, DigitalGlobe
    XML, DIMAP, OpenSfM, ...). Options are the fields of the library's
    ``SensorFitOptions`` and ``FitOptions``: ``height_range=(min, max)`` or
    ``dem=``, ``control_grid``, ``layers``, ``check_grid``, ``check_dem``,
    ``order``, ``denominator``, ``regularization`` ("auto", "none" or a
    lambda), ``all_variants``, ``inverse``, ``pixel_size_mm``,
    ``outputs``/``output`` (files to write; none: only returned),
    ``report_path``, ``overwrite``, ``model_format``, ``interior``.
    ``progress(fraction, message)`` is called as GDAL's progress; return
    False to cancel.

    Returns ``(model, report)``, report the dict ``rfm fit --json`` prints;
    for a file with several images, a list of them.
    """
    o = _rfm.SensorFitOptions()
    o.model_path = _path(model)
    _outputs(options)
    _apply(o, options, "fit_sensor")
    images, batch, warnings = _rfm.run_sensor_fit(o, progress)
    results = [Result(Model(m), json.loads(report), warnings=list(warnings))
               for m, report in images]
    return results if batch else results[0]


def _gcp_source(source, gcps, options: Dict[str, Any]) -> None:
    """Fills a GcpSource from a path or from arrays (col, row, lon, lat, h, ids, check)."""
    if "dem" in options:
        options["dem_path"] = options.pop("dem")
    if isinstance(gcps, (str, os.PathLike)):
        source.path = os.fspath(gcps)
        return
    if not isinstance(gcps, dict):
        raise UsageError("gcps: give a path or a dict of arrays col, row, lon, lat, h "
                         "(optional id, check)", kind="usage", key="gcps")
    missing = [k for k in ("col", "row", "lon", "lat", "h") if k not in gcps]
    if missing:
        raise UsageError(f"gcps: missing arrays {missing}", kind="usage", key="gcps")
    _, _, (c, r, x, y, z) = _arrays(gcps["col"], gcps["row"], gcps["lon"], gcps["lat"], gcps["h"])
    ids = [str(i) for i in gcps.get("id", gcps.get("ids", []))]
    check = [bool(b) for b in np.atleast_1d(gcps.get("check", []))]
    source.path = options.pop("name", "GCP arrays")
    source.set_points(c, r, x, y, z, ids, check)


def fit_gcps(gcps: Union[PathLike, Dict[str, ArrayLike]], **options):
    """Fits an RFM to ground control points (``rfm fit --gcps``).

    ``gcps`` is a file (CSV, QGIS .points, orthority GeoJSON, a GDAL dataset
    with GCPs) or a dict of arrays ``col``, ``row`` (GDAL pixel convention),
    ``lon``, ``lat``, ``h`` (WGS84, ellipsoidal), optional ``id`` and
    ``check`` (True: a check point). Options are the fields of the library's
    ``GcpFitJobOptions``, ``GcpFitOptions``, ``FitOptions``, ``GcpSource`` and
    ``GcpReadOptions``: ``order`` (1, 2, 3 or "auto"), ``denominator``
    ("separate", "common", "none" or "auto"), ``regularization``, ``folds``,
    ``outlier_threshold_px``, ``check_fraction``, ``srs``, ``dem``,
    ``pixel_convention``, ``image`` (points outside it are refused),
    ``outputs``/``output``, ``report_path``, ``overwrite``.

    Returns ``(model, report)``, report the dict ``rfm fit --gcps --json`` prints.
    """
    job = _rfm.GcpFitJobOptions()
    options = dict(options)
    if options.get("order") == "auto":
        options.pop("order")
        options["auto_order"] = True
    if options.get("denominator") == "auto":
        options.pop("denominator")
        options["auto_denominator"] = True
    _gcp_source(job.gcps, gcps, options)
    _outputs(options)
    _apply(job, options, "fit_gcps")
    model, report, warnings = _rfm.run_gcp_fit_job(job)
    return Result(Model(model), json.loads(report), warnings=list(warnings))


def refine(model: Union[Model, PathLike], gcps: Union[PathLike, Dict[str, ArrayLike]],
           correction: str = "auto", **options):
    """Refines an RPC with GCPs (``rfm refine``): the affine-corrected RFM.

    ``model`` is a :class:`Model` or a path; ``gcps`` as in :func:`fit_gcps`
    (points outside the model's image domain are refused unless
    ``allow_outside=True``). ``correction``: "auto" (the default:
    shift, shift-drift or affine chosen by leave-one-out error, as
    ``rfm refine`` does), "shift", "shift-drift" or "affine". Other options: the fields of
    ``RefineJobOptions``, ``RefineOptions``, ``GcpSource`` and
    ``GcpReadOptions`` (``outlier_threshold_px``, ``check_fraction``,
    ``srs``, ``dem``, ``outputs``, ``attach_image``, ``report_path``, ...).

    Returns ``(model, report)``: the exact corrected model (write it as .json)
    and the dict ``rfm refine --json`` prints; ``result.standard`` is the
    standard RPC with the correction folded in (write it as .RPB).
    """
    job = _rfm.RefineJobOptions()
    options = dict(options)
    options["correction"] = correction
    if isinstance(model, Model):
        job.source = model._m
        job.source_path = model.source_path or "model"
    else:
        job.source_path = _path(model)
    _gcp_source(job.gcps, gcps, options)
    _outputs(options)
    _apply(job, options, "refine")
    corrected, standard, report = _rfm.run_refine_job(job)
    return Result(Model(corrected), json.loads(report), standard=Model(standard))


_ORTHO_ALIASES = {"t_srs": "target_srs", "tr": "resolution", "te": "extent", "r": "resampling",
                  "of": "format", "co": "creation_options", "wo": "warp_options",
                  "et": "max_error", "ts": "size", "te_srs": "extent_srs",
                  "tap": "target_aligned", "ot": "output_type", "srcnodata": "src_nodata",
                  "dstnodata": "dst_nodata", "dstalpha": "dst_alpha",
                  "nosrcalpha": "no_src_alpha", "wm": "warp_memory",
                  "to": "transformer_options"}


def ortho(image: PathLike, out: PathLike, dem: Optional[PathLike] = None,
          height: Optional[float] = None, model: Optional[Union[Model, PathLike]] = None,
          progress: Optional[Callable[[float, str], Any]] = None, **options) -> Dict[str, Any]:
    """Orthorectifies ``image`` into ``out`` (``rfm ortho``), GIL released.

    Heights from ``dem`` (any GDAL raster) or a constant ``height``. ``model``:
    a path or a :class:`Model` read from a file (default: the RPC GDAL finds
    for the image). gdalwarp-like options, by gdalwarp's name or the
    library's: ``t_srs``/``target_srs``, ``tr``/``resolution`` (x, y),
    ``te``/``extent`` (xmin, ymin, xmax, ymax), ``r``/``resampling``,
    ``of``/``format`` (any GDAL raster driver, or "VRT"),
    ``co``/``creation_options``, ``wo``/``warp_options``, ``multi``,
    ``et``/``max_error``, ``ts``/``size``, ``te_srs``/``extent_srs``,
    ``tap``/``target_aligned``, ``ot``/``output_type``,
    ``srcnodata``/``src_nodata``, ``dstnodata``/``dst_nodata``,
    ``dstalpha``/``dst_alpha``, ``nosrcalpha``/``no_src_alpha``, ``nomd``
    (``copy_metadata=False``), ``wm``/``warp_memory``,
    ``to``/``transformer_options``, ``vrt_plugin_transformer``,
    ``vrt_relative_dem``, ``knot_spacing``, ``terrain_approx``,
    ``overwrite``, and the DEM's ``interpolation``, ``fallback_height``. ``progress(fraction, message)``
    is called as GDAL's progress; return False to cancel.

    Returns the dict ``rfm ortho --json`` prints (output, width, height,
    geotransform, points, exact_points).
    """
    if (dem is None) == (height is None):
        raise UsageError("give dem or height, not both and not neither", kind="usage", key="dem")
    o = _rfm.OrthoOptions()
    o.image_path = _path(image)
    o.output_path = _path(out)
    if dem is not None:
        o.heights.dem_path = _path(dem)
    else:
        o.heights.constant = float(height)
    if isinstance(model, Model):
        if not model.source_path:
            raise UsageError("ortho: model= needs a file; write the model first", kind="usage",
                             key="model")
        o.model_path = model.source_path
    elif model is not None:
        o.model_path = _path(model)
    opts = {_ORTHO_ALIASES.get(k, k): v for k, v in options.items()}
    if opts.pop("nomd", False):
        opts["copy_metadata"] = False
    for k in ("src_nodata", "dst_nodata"):
        if k in opts and not isinstance(opts[k], str):
            v = opts[k]
            opts[k] = " ".join(map(str, v)) if isinstance(v, (list, tuple)) else str(v)
    for k in ("creation_options", "warp_options", "transformer_options"):
        if k in opts:
            opts[k] = [opts[k]] if isinstance(opts[k], str) else list(opts[k])
    _apply(o, opts, "ortho")
    return json.loads(_rfm.orthorectify(o, progress))
