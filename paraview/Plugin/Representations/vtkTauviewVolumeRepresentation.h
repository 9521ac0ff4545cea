/**
 * @class vtkTauviewVolumeRepresentation
 * @brief ParaView's image volume representation with tauview's mapper.
 *
 * vtkImageVolumeRepresentation reports each rank's bounds for ordered compositing; this
 * subclass swaps in vtkTauviewVolumeMapper, asks the pipeline for the ghost planes that the
 * segment entering a piece needs (ceil(d / spacing), plus one for the central-difference
 * gradients of shading at those planes), reports the piece's own (non-ghost)
 * bounds for the compositing order, and forwards tauview's options.
 */
#ifndef vtkTauviewVolumeRepresentation_h
#define vtkTauviewVolumeRepresentation_h

#include "TauviewVolumeRepresentationsModule.h"  // for export macro
#include "vtkImageVolumeRepresentation.h"

class vtkTauviewVolumeMapper;

class TAUVIEWVOLUMEREPRESENTATIONS_EXPORT vtkTauviewVolumeRepresentation
  : public vtkImageVolumeRepresentation
{
public:
  static vtkTauviewVolumeRepresentation* New();
  vtkTypeMacro(vtkTauviewVolumeRepresentation, vtkImageVolumeRepresentation);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  int ProcessViewRequest(vtkInformationRequestKey* request_type, vtkInformation* inInfo,
    vtkInformation* outInfo) override;

  ///@{
  /// tauview's options (vtkTauviewVolumeMapper).
  void SetTauviewMethod(int method);
  void SetTauviewSampleDistance(double d);
  void SetTauviewThreshold(double t);
  void SetTauviewEarlyRayTermination(double a);
  void SetTauviewEmptySpaceSkipping(bool on);
  void SetTauviewThreads(int n);
  void SetTauviewLight(int light);  // 0 headlight, 1 fixed
  void SetTauviewLightAzimuth(double degrees);
  void SetTauviewLightElevation(double degrees);
  void SetTauviewGradientOpacity(bool on);
  void SetTauviewGradientOpacityRange(double lo, double hi);
  ///@}

protected:
  vtkTauviewVolumeRepresentation();
  ~vtkTauviewVolumeRepresentation() override;

  int RequestUpdateExtent(vtkInformation* request, vtkInformationVector** inputVector,
    vtkInformationVector* outputVector) override;
  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;
  void UpdateMapperParameters() override;

  vtkTauviewVolumeMapper* TauviewMapper;
  int GhostLevels = 2;
  double MinSpacing = 1.0;
  int OwnExtent[6] = { 0, -1, 0, -1, 0, -1 };
  double OwnBounds[6] = { 1, -1, 1, -1, 1, -1 };

private:
  vtkTauviewVolumeRepresentation(const vtkTauviewVolumeRepresentation&) = delete;
  void operator=(const vtkTauviewVolumeRepresentation&) = delete;
};

#endif
