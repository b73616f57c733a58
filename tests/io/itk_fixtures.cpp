#include "io/itk_fixtures.hpp"

#include <itkImageFileWriter.h>
#include <itkMetaDataObject.h>

#include "core/itk_bridge.hpp"

namespace rvmedial::testing {

void write_4d(const std::vector<LabelImage>& phases, const std::filesystem::path& path) {
  using Image = itk::Image<unsigned char, 4>;
  auto img = Image::New();
  Image::RegionType region;
  Image::SpacingType sp;
  Image::PointType org;
  Image::DirectionType dir;
  dir.SetIdentity();
  const LabelImage& g = phases.front();
  for (int a = 0; a < 3; ++a) {
    region.SetSize(a, g.size[a]);
    sp[a] = g.spacing[a];
    org[a] = g.origin[a];
    for (int b = 0; b < 3; ++b) dir(a, b) = g.dir(a, b);
  }
  region.SetSize(3, phases.size());
  sp[3] = 40.0;  // ms between phases
  org[3] = 0;
  img->SetRegions(region);
  img->SetSpacing(sp);
  img->SetOrigin(org);
  img->SetDirection(dir);
  img->Allocate();
  unsigned char* buf = img->GetBufferPointer();
  for (const auto& p : phases) {
    if (p.voxels.size() != g.voxel_count())
      throw std::runtime_error("write_4d: phases differ in size");
    for (auto v : p.voxels) *buf++ = static_cast<unsigned char>(v);
  }
  auto w = itk::ImageFileWriter<Image>::New();
  w->SetFileName(path.string());
  w->SetInput(img);
  w->Update();
}

void write_seg_nrrd(const LabelImage& image,
                    const std::vector<std::pair<int, std::string>>& segments,
                    const std::filesystem::path& path) {
  auto img = detail::to_itk<unsigned char>(
      image, [](std::int32_t v) { return static_cast<unsigned char>(v); });
  auto& dict = img->GetMetaDataDictionary();
  for (std::size_t i = 0; i < segments.size(); ++i) {
    const std::string key = "Segment" + std::to_string(i);
    itk::EncapsulateMetaData<std::string>(dict, key + "_LabelValue",
                                          std::to_string(segments[i].first));
    itk::EncapsulateMetaData<std::string>(dict, key + "_Name", segments[i].second);
    itk::EncapsulateMetaData<std::string>(dict, key + "_Layer", "0");
  }
  auto w = itk::ImageFileWriter<itk::Image<unsigned char, 3>>::New();
  w->SetFileName(path.string());
  w->SetInput(img);
  w->Update();
}

void write_float(const LabelImage& image, float offset, const std::filesystem::path& path) {
  auto img = detail::to_itk<float>(
      image, [offset](std::int32_t v) { return static_cast<float>(v) + offset; });
  auto w = itk::ImageFileWriter<itk::Image<float, 3>>::New();
  w->SetFileName(path.string());
  w->SetInput(img);
  w->Update();
}

}  // namespace rvmedial::testing
