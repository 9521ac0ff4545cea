#include "vtkTauviewVolumeRepresentation.h"

#include "vtkExtentTranslator.h"
#include "vtkImageData.h"
#include "vtkInformation.h"
#include "vtkInformationVector.h"
#include "vtkNew.h"
#include "vtkObjectFactory.h"
#include "vtkPVRenderView.h"
#include "vtkPVView.h"
#include "vtkStreamingDemandDrivenPipeline.h"
#include "vtkTauviewVolumeMapper.h"

#include <algorithm>
#include <cmath>

vtkStandardNewMacro(vtkTauviewVolumeRepresentation);

vtkTauviewVolumeRepresentation::vtkTauviewVolumeRepresentation()
{
  vtkNew<vtkTauviewVolumeMapper> mapper;
  this->TauviewMapper = mapper;
  this->VolumeMapper = mapper.GetPointer();  // the superclass's smart pointer keeps it
}

vtkTauviewVolumeRepresentation::~vtkTauviewVolumeRepresentation() = default;

void vtkTauviewVolumeRepresentation::SetTauviewMethod(int method)
{
  this->TauviewMapper->SetMethod(method);
}

void vtkTauviewVolumeRepresentation::SetTauviewSampleDistance(double d)
{
  this->TauviewMapper->SetSampleDistance(d);
  // The segment entering a piece starts up to d before its own box: that many ghost planes
  // (at the data's spacing of the last update; 1 for d up to one voxel). Shading's gradient at
  // the outermost of them is a central difference: one plane more, so that a piece's gradients
  // are those of the whole volume (taken always: Shade is the volume property's, set apart from
  // this representation, and one plane is cheap).
  const int ghosts = 1 + std::max(1, int(std::ceil(this->TauviewMapper->GetSampleDistance() / this->MinSpacing - 1e-9)));
  if (ghosts != this->GhostLevels)
  {
    this->GhostLevels = ghosts;
    this->MarkModified();
  }
}

void vtkTauviewVolumeRepresentation::SetTauviewThreshold(double t)
{
  this->TauviewMapper->SetThreshold(t);
}

void vtkTauviewVolumeRepresentation::SetTauviewEarlyRayTermination(double a)
{
  this->TauviewMapper->SetEarlyRayTermination(a);
}

void vtkTauviewVolumeRepresentation::SetTauviewEmptySpaceSkipping(bool on)
{
  this->TauviewMapper->SetEmptySpaceSkipping(on);
}

void vtkTauviewVolumeRepresentation::SetTauviewThreads(int n)
{
  this->TauviewMapper->SetThreads(n);
}

void vtkTauviewVolumeRepresentation::SetTauviewLight(int light)
{
  this->TauviewMapper->SetLight(light);
}

void vtkTauviewVolumeRepresentation::SetTauviewLightAzimuth(double degrees)
{
  this->TauviewMapper->SetLightAzimuth(degrees);
}

void vtkTauviewVolumeRepresentation::SetTauviewLightElevation(double degrees)
{
  this->TauviewMapper->SetLightElevation(degrees);
}

void vtkTauviewVolumeRepresentation::SetTauviewGradientOpacity(bool on)
{
  this->TauviewMapper->SetGradientOpacity(on);
}

void vtkTauviewVolumeRepresentation::SetTauviewGradientOpacityRange(double lo, double hi)
{
  this->TauviewMapper->SetGradientOpacityRange(lo, hi);
}

int vtkTauviewVolumeRepresentation::RequestUpdateExtent(
  vtkInformation* request, vtkInformationVector** inputVector, vtkInformationVector* outputVector)
{
  if (!this->Superclass::RequestUpdateExtent(request, inputVector, outputVector))
  {
    return 0;
  }
  for (int i = 0; i < inputVector[0]->GetNumberOfInformationObjects(); ++i)
  {
    vtkInformation* info = inputVector[0]->GetInformationObject(i);
    const int asked = info->Has(vtkStreamingDemandDrivenPipeline::UPDATE_NUMBER_OF_GHOST_LEVELS())
      ? info->Get(vtkStreamingDemandDrivenPipeline::UPDATE_NUMBER_OF_GHOST_LEVELS())
      : 0;
    info->Set(vtkStreamingDemandDrivenPipeline::UPDATE_NUMBER_OF_GHOST_LEVELS(), std::max(asked, this->GhostLevels));
  }
  return 1;
}

int vtkTauviewVolumeRepresentation::RequestData(
  vtkInformation* request, vtkInformationVector** inputVector, vtkInformationVector* outputVector)
{
  // The superclass crops ghost cells it can see (a ghost array) and records the whole extent.
  if (!this->Superclass::RequestData(request, inputVector, outputVector))
  {
    return 0;
  }
  this->OwnBounds[0] = this->OwnBounds[2] = this->OwnBounds[4] = 1;
  this->OwnBounds[1] = this->OwnBounds[3] = this->OwnBounds[5] = -1;
  vtkImageData* input = inputVector[0]->GetNumberOfInformationObjects() == 1
    ? vtkImageData::GetData(inputVector[0], 0)
    : nullptr;
  if (!input)
  {
    return 1;
  }
  int ext[6];
  input->GetExtent(ext);
  // This rank's own extent: what it would get without ghost planes. Readers that add planes
  // but no ghost array (the raw, NRRD and XML image readers) are undone by the same split the
  // pipeline made; if that does not fit the data, the data is taken as its own.
  int own[6];
  std::copy(ext, ext + 6, own);
  if (input->HasAnyGhostCells())
  {
    if (auto* cropped = vtkImageData::SafeDownCast(this->Cache))
    {
      cropped->GetExtent(own);
    }
  }
  else
  {
    vtkInformation* info = inputVector[0]->GetInformationObject(0);
    const int piece = info->Get(vtkStreamingDemandDrivenPipeline::UPDATE_PIECE_NUMBER());
    const int pieces = info->Get(vtkStreamingDemandDrivenPipeline::UPDATE_NUMBER_OF_PIECES());
    int split[6];
    vtkNew<vtkExtentTranslator> translator;
    if (pieces > 1 &&
      translator->PieceToExtentThreadSafe(
        piece, pieces, 0, this->WholeExtent, split, vtkExtentTranslator::BLOCK_MODE, 0))
    {
      bool inside = true;
      for (int a = 0; a < 3; ++a)
      {
        inside = inside && split[2 * a] >= ext[2 * a] && split[2 * a + 1] <= ext[2 * a + 1] &&
          split[2 * a] <= split[2 * a + 1];
      }
      if (inside)
      {
        std::copy(split, split + 6, own);
      }
    }
  }
  std::copy(own, own + 6, this->OwnExtent);
  double origin[3], spacing[3];
  input->GetOrigin(origin);
  input->GetSpacing(spacing);
  this->MinSpacing = std::max(1e-12, std::min({ spacing[0], spacing[1], spacing[2] }));
  for (int a = 0; a < 3; ++a)
  {
    this->OwnBounds[2 * a] = origin[a] + spacing[a] * own[2 * a];
    this->OwnBounds[2 * a + 1] = origin[a] + spacing[a] * own[2 * a + 1];
  }
  // The mapper gets the data with its ghost planes.
  vtkNew<vtkImageData> cache;
  cache->ShallowCopy(input);
  this->Cache = cache.GetPointer();
  return 1;
}

int vtkTauviewVolumeRepresentation::ProcessViewRequest(
  vtkInformationRequestKey* request_type, vtkInformation* inInfo, vtkInformation* outInfo)
{
  if (!this->Superclass::ProcessViewRequest(request_type, inInfo, outInfo))
  {
    return 0;
  }
  if (request_type == vtkPVView::REQUEST_UPDATE() && this->OwnBounds[0] <= this->OwnBounds[1])
  {
    // Ordered compositing sorts the ranks by their own boxes (ghost planes overlap).
    vtkPVRenderView::SetGeometryBounds(inInfo, this, this->OwnBounds);
    vtkPVRenderView::SetOrderedCompositingConfiguration(
      inInfo, this, vtkPVRenderView::USE_BOUNDS_FOR_REDISTRIBUTION, this->OwnBounds);
  }
  return 1;
}

void vtkTauviewVolumeRepresentation::UpdateMapperParameters()
{
  this->Superclass::UpdateMapperParameters();
  this->TauviewMapper->SetPieceExtents(this->OwnExtent, this->WholeExtent);
}

void vtkTauviewVolumeRepresentation::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "GhostLevels: " << this->GhostLevels << "\n";
}
