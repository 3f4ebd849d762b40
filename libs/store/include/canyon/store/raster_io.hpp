#pragma once
// Raster files of the tile store, through GDAL: cloud-optimized GeoTIFFs (COG driver, DEFLATE,
// internal tiling and overviews) with CRS, nodata, band descriptions and units, written
// atomically (a `.part` file, fsync, rename, fsync of the directory), and VRT mosaics.

#include <string>
#include <vector>

namespace canyon::store {

// North-up grid: pixel (col, row) covers [left + col*pixel, left + (col+1)*pixel] x
// [top - (row+1)*pixel, top - row*pixel].
struct RasterGrid {
  std::string crs_wkt;
  double left = 0, top = 0, pixel = 1;
  int cols = 0, rows = 0;
};

struct FloatBand {
  std::string name;               // band description, e.g. error_max_m
  std::string unit;               // e.g. "m", "" for counts
  std::string description;        // long text, stored as band metadata DESCRIPTION_LONG
  const float* values = nullptr;  // rows x cols, row 0 = north
};

// Writes a multi-band Float32 COG with `nodata`. Throws std::runtime_error naming the file and
// GDAL's message; nothing is left at `path` on failure (the .part file is removed).
void write_float_cog(const std::string& path, const RasterGrid& grid,
                     const std::vector<FloatBand>& bands, float nodata);

// Writes a one-band Byte COG (bit flags; no nodata) with the meaning of each bit as metadata.
void write_mask_cog(const std::string& path, const RasterGrid& grid, const std::string& name,
                    const unsigned char* values, const std::vector<std::string>& bit_meanings);

// Builds a VRT mosaic of band `band` of `sources` (absolute, or relative to the current
// directory), atomically; the VRT refers to them by paths relative to itself.
void write_vrt_mosaic(const std::string& path, const std::vector<std::string>& sources, int band,
                      const std::string& description);

// Reads band `band` (1-based) as Float32; `grid` receives the raster's georeferencing.
std::vector<float> read_float_band(const std::string& path, int band, RasterGrid& grid,
                                   double* nodata = nullptr);

// Point queries on one band of a raster (like gdallocationinfo): the dataset stays open between
// queries. Not thread-safe (one per thread).
class RasterSampler {
 public:
  enum class Status { Value, NoData, Outside };
  struct Sample {
    Status status = Status::Outside;
    double value = 0;
  };
  RasterSampler(const std::string& path, int band = 1);  // throws std::runtime_error
  ~RasterSampler();
  RasterSampler(const RasterSampler&) = delete;
  RasterSampler& operator=(const RasterSampler&) = delete;
  // (x, y) in the raster's CRS.
  Sample at(double x, double y) const;

 private:
  void* dataset_ = nullptr;  // GDALDatasetH
  void* band_ = nullptr;     // GDALRasterBandH
  double gt_[6] = {0, 1, 0, 0, 0, -1};
  int cols_ = 0, rows_ = 0;
  bool has_nodata_ = false;
  double nodata_ = 0;
  std::string path_;
};

}  // namespace canyon::store
