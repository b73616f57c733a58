// librvmedial_dicom.so: ITK's DICOM image IO (GDCM), loaded only when a file needs it
// (io/image_io.cpp, dicom_io()). GDCM builds its data dictionaries when its libraries load:
// about 40 ms, half of the whole program's start-up, paid on every run otherwise.
#include <gdcmTrace.h>
#include <itkGDCMImageIOFactory.h>

extern "C" __attribute__((visibility("default"))) void rvmedial_register_dicom_io() {
  // GDCM prints its warnings (a file without a modality, say) to stderr itself; what matters
  // reaches the caller as an ITK exception.
  gdcm::Trace::WarningOff();
  itk::GDCMImageIOFactory::RegisterOneFactory();
}
