<RFMTransformer>
                <Model>{
  "format": "rfm-model",
  "version": 1,
  "ground_crs": "EPSG:4979",
  "pixel_convention": "rpc00b-center",
  "normalization": {
    "line_off": 199.5,
    "samp_off": 299.5,
    "lat_off": 45.0,
    "lon_off": 7.0,
    "height_off": 500.0,
    "line_scale": 200.0,
    "samp_scale": 300.0,
    "lat_scale": 0.003599331424187957,
    "lon_scale": 0.007622458002851585,
    "height_scale": 500.0
  },
  "variant": {
    "order": 2,
    "denominator": "separate"
  },
  "line_num_coeff": [
    -0.003,
    -0.03,
    -1.0,
    0.05,
    0.0,
    0.0,
    0.003,
    0.0,
    0.008,
    0.0,
    0.0,
    0.0,
    0.0,
    0.0,
    0.0,
    0.0,
    0.0,
    0.0,
    0.0,
    0.0
  ],
  "line_den_coeff": [
    1.0,
    0.01,
    -0.012,
    0.001,
    0.0,
    0.0,
    0.0,
    0.0,
    0.0,
    0.0,
    0.0,
    0.0,
    0.0,
    0.0,
    0.0,
    0.0,
    0.0,
    0.0,
    0.0,
    0.0
  ],
  "samp_num_coeff": [
    0.002,
    1.0,
    0.04,
    0.15,
    0.01,
    0.002,
    0.0,
    0.006,
    0.0,
    0.0,
    0.0,
    0.0,
    0.0,
    0.0,
    0.0,
    0.0,
    0.0,
    0.0,
    0.0,
    0.0
  ],
  "samp_den_coeff": [
    1.0,
    0.015,
    0.008,
    0.002,
    0.0,
    0.0,
    0.0,
    0.0,
    0.0,
    0.0,
    0.0,
    0.0,
    0.0,
    0.0,
    0.0,
    0.0,
    0.0,
    0.0,
    0.0,
    0.0
  ],
  "err_bias": 1.5,
  "err_rand": 0.5
}
</Model>
                <Height>0</Height>
                <DEM>samples/ortho/ortho_dem.tif</DEM>
                <DEMInterpolation>bilinear</DEMInterpolation>
                <DEMBand>1</DEMBand>
                <RatioX>1</RatioX>
                <RatioY>1</RatioY>
                <PixelTolerance>1.0000000000000001e-09</PixelTolerance>
              </RFMTransformer>
