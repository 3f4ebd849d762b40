#include "canyon/store/raster_io.hpp"

#include <cpl_error.h>
#include <cpl_string.h>
#include <gdal_priv.h>
#include <gdal_utils.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <memory>
#include <stdexcept>

#include "canyon/store/durable_file.hpp"

namespace canyon::store {
namespace {

std::string gdal_message() {
  const char* m = CPLGetLastErrorMsg();
  return m && *m ? m : "unknown GDAL error";
}

struct DatasetCloser {
  void operator()(GDALDataset* d) const { GDALClose(d); }
};
using DatasetPtr = std::unique_ptr<GDALDataset, DatasetCloser>;

DatasetPtr memory_dataset(const RasterGrid& g, int bands, GDALDataType type) {
  GDALAllRegister();
  GDALDriver* mem = GetGDALDriverManager()->GetDriverByName("MEM");
  if (!mem) throw std::runtime_error("GDAL has no MEM driver");
  DatasetPtr ds(mem->Create("", g.cols, g.rows, bands, type, nullptr));
  if (!ds) throw std::runtime_error("GDAL MEM dataset: " + gdal_message());
  double gt[6] = {g.left, g.pixel, 0, g.top, 0, -g.pixel};
  ds->SetGeoTransform(gt);
  if (!g.crs_wkt.empty()) ds->SetProjection(g.crs_wkt.c_str());
  return ds;
}

// COG from an in-memory dataset to `path` through its .part file.
void create_cog(const std::string& path, GDALDataset& src, const char* resampling) {
  GDALDriver* cog = GetGDALDriverManager()->GetDriverByName("COG");
  if (!cog) throw std::runtime_error("GDAL has no COG driver (GDAL >= 3.1 needed)");
  std::filesystem::create_directories(std::filesystem::path(path).parent_path());
  const std::string part = part_path(path);
  CPLStringList options;
  options.SetNameValue("COMPRESS", "DEFLATE");
  options.SetNameValue("PREDICTOR", "YES");
  // 128-pixel blocks so a 256-cell tile gets one overview level; larger tiles get more.
  options.SetNameValue("BLOCKSIZE", "128");
  options.SetNameValue("OVERVIEWS", "AUTO");
  // Nearest: an overview pixel is a real cell value (no averaged-away worst case).
  options.SetNameValue("OVERVIEW_RESAMPLING", resampling);
  options.SetNameValue("NUM_THREADS", "1");
  CPLErrorReset();
  GDALDataset* out = cog->CreateCopy(part.c_str(), &src, FALSE, options.List(), nullptr, nullptr);
  bool ok = out != nullptr;
  if (out) {
    GDALClose(out);  // void in GDAL 3.6: a failed flush shows in the error state
    ok = CPLGetLastErrorType() < CE_Failure;
  }
  if (!ok) {
    const std::string msg = gdal_message();
    std::error_code ec;
    std::filesystem::remove(part, ec);
    throw std::runtime_error(path + ": cannot write the GeoTIFF: " + msg);
  }
  commit_part(path);
}

// GDAL writes a source relative to the VRT only when it lies below the VRT's directory; the
// store's mosaics/ and rasters/ are siblings, so rewrite absolute sources as ../ paths.
void relativize_sources(const std::string& vrt_file, const std::filesystem::path& vrt_dir) {
  std::ifstream in(vrt_file);
  std::string xml((std::istreambuf_iterator<char>(in)), {});
  in.close();
  const std::string open = "<SourceFilename relativeToVRT=\"0\">", close = "</SourceFilename>";
  std::string out;
  std::size_t pos = 0;
  const auto base = std::filesystem::absolute(vrt_dir).lexically_normal();
  while (true) {
    const std::size_t a = xml.find(open, pos);
    if (a == std::string::npos) break;
    const std::size_t b = xml.find(close, a);
    if (b == std::string::npos) break;
    const std::string source = xml.substr(a + open.size(), b - a - open.size());
    out.append(xml, pos, a - pos);
    out += "<SourceFilename relativeToVRT=\"1\">" +
           std::filesystem::path(source).lexically_relative(base).string() + close;
    pos = b + close.size();
  }
  out.append(xml, pos, std::string::npos);
  std::ofstream(vrt_file, std::ios::trunc) << out;
}

}  // namespace

void write_float_cog(const std::string& path, const RasterGrid& grid,
                     const std::vector<FloatBand>& bands, float nodata) {
  DatasetPtr ds = memory_dataset(grid, static_cast<int>(bands.size()), GDT_Float32);
  for (std::size_t b = 0; b < bands.size(); ++b) {
    GDALRasterBand* band = ds->GetRasterBand(static_cast<int>(b) + 1);
    if (band->RasterIO(GF_Write, 0, 0, grid.cols, grid.rows, const_cast<float*>(bands[b].values),
                       grid.cols, grid.rows, GDT_Float32, 0, 0) != CE_None) {
      throw std::runtime_error(path + ": " + gdal_message());
    }
    band->SetNoDataValue(nodata);
    band->SetDescription(bands[b].name.c_str());
    band->SetUnitType(bands[b].unit.c_str());
    band->SetMetadataItem("DESCRIPTION_LONG", bands[b].description.c_str());
  }
  create_cog(path, *ds, "NEAREST");
}

void write_mask_cog(const std::string& path, const RasterGrid& grid, const std::string& name,
                    const unsigned char* values, const std::vector<std::string>& bit_meanings) {
  DatasetPtr ds = memory_dataset(grid, 1, GDT_Byte);
  GDALRasterBand* band = ds->GetRasterBand(1);
  if (band->RasterIO(GF_Write, 0, 0, grid.cols, grid.rows, const_cast<unsigned char*>(values),
                     grid.cols, grid.rows, GDT_Byte, 0, 0) != CE_None) {
    throw std::runtime_error(path + ": " + gdal_message());
  }
  band->SetDescription(name.c_str());
  for (std::size_t i = 0; i < bit_meanings.size(); ++i) {
    band->SetMetadataItem(("BIT_" + std::to_string(i)).c_str(), bit_meanings[i].c_str());
  }
  create_cog(path, *ds, "NEAREST");
}

void write_vrt_mosaic(const std::string& path, const std::vector<std::string>& sources, int band,
                      const std::string& description) {
  GDALAllRegister();
  std::filesystem::create_directories(std::filesystem::path(path).parent_path());
  const std::string part = part_path(path);
  CPLStringList args;
  args.AddString("-b");
  args.AddString(std::to_string(band).c_str());
  GDALBuildVRTOptions* opts = GDALBuildVRTOptionsNew(args.List(), nullptr);
  // Absolute names in; relative to the VRT out (relativize_sources), so a store can be moved or
  // served as a whole.
  std::vector<std::string> absolute;
  for (const auto& s : sources)
    absolute.push_back(std::filesystem::absolute(s).lexically_normal().string());
  std::vector<const char*> names;
  for (const auto& s : absolute) names.push_back(s.c_str());
  int usage_error = 0;
  CPLErrorReset();
  GDALDatasetH out = GDALBuildVRT(part.c_str(), static_cast<int>(names.size()), nullptr,
                                  names.data(), opts, &usage_error);
  GDALBuildVRTOptionsFree(opts);
  if (!out) throw std::runtime_error(path + ": cannot build the VRT: " + gdal_message());
  GDALSetDescription(GDALGetRasterBand(out, 1), description.c_str());
  GDALClose(out);
  if (CPLGetLastErrorType() >= CE_Failure)
    throw std::runtime_error(path + ": cannot write the VRT: " + gdal_message());
  relativize_sources(part, std::filesystem::path(path).parent_path());
  commit_part(path);
}

std::vector<float> read_float_band(const std::string& path, int band, RasterGrid& grid,
                                   double* nodata) {
  GDALAllRegister();
  DatasetPtr ds(static_cast<GDALDataset*>(
      GDALOpenEx(path.c_str(), GDAL_OF_RASTER | GDAL_OF_READONLY, nullptr, nullptr, nullptr)));
  if (!ds) throw std::runtime_error(path + ": cannot open: " + gdal_message());
  if (band < 1 || band > ds->GetRasterCount())
    throw std::runtime_error(path + ": no band " + std::to_string(band));
  double gt[6];
  ds->GetGeoTransform(gt);
  grid.left = gt[0];
  grid.top = gt[3];
  grid.pixel = gt[1];
  grid.cols = ds->GetRasterXSize();
  grid.rows = ds->GetRasterYSize();
  const char* wkt = ds->GetProjectionRef();
  grid.crs_wkt = wkt ? wkt : "";
  std::vector<float> out(static_cast<std::size_t>(grid.cols) * static_cast<std::size_t>(grid.rows));
  GDALRasterBand* b = ds->GetRasterBand(band);
  if (b->RasterIO(GF_Read, 0, 0, grid.cols, grid.rows, out.data(), grid.cols, grid.rows,
                  GDT_Float32, 0, 0) != CE_None) {
    throw std::runtime_error(path + ": cannot read: " + gdal_message());
  }
  if (nodata) {
    int has = 0;
    *nodata = b->GetNoDataValue(&has);
    if (!has) *nodata = std::numeric_limits<double>::quiet_NaN();
  }
  return out;
}

RasterSampler::RasterSampler(const std::string& path, int band) : path_(path) {
  GDALAllRegister();
  dataset_ = GDALOpen(path.c_str(), GA_ReadOnly);
  if (!dataset_) throw std::runtime_error(path + ": cannot open: " + gdal_message());
  auto* ds = static_cast<GDALDataset*>(dataset_);
  if (band < 1 || band > ds->GetRasterCount()) {
    GDALClose(ds);
    throw std::runtime_error(path + ": no band " + std::to_string(band));
  }
  band_ = ds->GetRasterBand(band);
  ds->GetGeoTransform(gt_);
  cols_ = ds->GetRasterXSize();
  rows_ = ds->GetRasterYSize();
  int has = 0;
  nodata_ = static_cast<GDALRasterBand*>(band_)->GetNoDataValue(&has);
  has_nodata_ = has != 0;
}

RasterSampler::~RasterSampler() {
  if (dataset_) GDALClose(static_cast<GDALDataset*>(dataset_));
}

RasterSampler::Sample RasterSampler::at(double x, double y) const {
  Sample s;
  // North-up rasters only (what the store writes): no rotation terms.
  const double col = (x - gt_[0]) / gt_[1], row = (y - gt_[3]) / gt_[5];
  if (!(col >= 0 && row >= 0 && col < cols_ && row < rows_)) return s;
  float v = 0;
  if (static_cast<GDALRasterBand*>(band_)->RasterIO(GF_Read, static_cast<int>(col),
                                                    static_cast<int>(row), 1, 1, &v, 1, 1,
                                                    GDT_Float32, 0, 0) != CE_None) {
    throw std::runtime_error(path_ + ": cannot read: " + gdal_message());
  }
  s.value = v;
  s.status =
      (has_nodata_ && static_cast<double>(v) == static_cast<double>(static_cast<float>(nodata_)))
          ? Status::NoData
          : Status::Value;
  return s;
}

}  // namespace canyon::store
