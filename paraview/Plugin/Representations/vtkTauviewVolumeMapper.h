/**
 * @class vtkTauviewVolumeMapper
 * @brief tauview's pre-integrated SIMD CPU raycaster as a VTK volume mapper.
 *
 * Renders this rank's vtkImageData piece (one component: uint8, uint16, int16, float32) with
 * tauview's renderer and draws the image, premultiplied, at the volume's depth
 * (vtkOpenGLTauviewImageDisplay: blend ONE, ONE_MINUS_SRC_ALPHA, as VTK's CPU ray-cast mapper),
 * so IceT's ordered compositing blends the ranks' images.
 *
 * Rays come from the renderer's composite projection matrix (inverse view-projection), so
 * IceT's per-rank viewports work. With SetPieceExtents(), samples sit where the whole volume's
 * ray puts them and the piece composites only the segments ending in its own (non-ghost)
 * extent: the ranks' segments add up to the serial ray (docs/paraview.md).
 *
 * Shading (tauview's gradient lighting) follows the volume property: ShadeOn, Ambient, Diffuse,
 * Specular and SpecularPower of component 0, so ParaView's own "Shade" and lighting properties
 * drive it. VTK has no single-light choice on the property: the light (headlight or fixed in the
 * scene) is this mapper's.
 */
#ifndef vtkTauviewVolumeMapper_h
#define vtkTauviewVolumeMapper_h

#include "TauviewVolumeRepresentationsModule.h"  // for export macro
#include "vtkVolumeMapper.h"

class TAUVIEWVOLUMEREPRESENTATIONS_EXPORT vtkTauviewVolumeMapper : public vtkVolumeMapper
{
public:
  static vtkTauviewVolumeMapper* New();
  vtkTypeMacro(vtkTauviewVolumeMapper, vtkVolumeMapper);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  void Render(vtkRenderer* ren, vtkVolume* vol) override;
  void ReleaseGraphicsResources(vtkWindow*) override;

  /// Classification: 0 standard, 1 preint, 2 preint-simple, 3 preint-exact, 4 preint-full,
  /// 5 reference (tauview's --method order).
  vtkSetClampMacro(Method, int, 0, 5);
  vtkGetMacro(Method, int);
  /// Sample distance d in world units.
  vtkSetClampMacro(SampleDistance, double, 1e-3, 1e3);
  vtkGetMacro(SampleDistance, double);
  /// Data value below which segments are skipped; 0: off.
  vtkSetMacro(Threshold, double);
  vtkGetMacro(Threshold, double);
  /// Early ray termination when the translucency falls below this; 0: off.
  vtkSetClampMacro(EarlyRayTermination, double, 0.0, 0.999);
  vtkGetMacro(EarlyRayTermination, double);
  vtkSetMacro(EmptySpaceSkipping, bool);
  vtkGetMacro(EmptySpaceSkipping, bool);
  /// Render threads per rank; 0: one per hardware thread.
  vtkSetClampMacro(Threads, int, 0, 1024);
  vtkGetMacro(Threads, int);
  /// The shading light: 0 a headlight, 1 fixed in the scene, arriving from (LightAzimuth,
  /// LightElevation) degrees in tauview's orbit convention (0, 0: from +z; `--light fixed:AZ,EL`).
  vtkSetClampMacro(Light, int, 0, 1);
  vtkGetMacro(Light, int);
  vtkSetMacro(LightAzimuth, double);
  vtkGetMacro(LightAzimuth, double);
  vtkSetMacro(LightElevation, double);
  vtkGetMacro(LightElevation, double);
  /// Gradient-magnitude opacity (tauview's --gradient-opacity LO,HI), with Shade on: each
  /// sample's extinction scaled by clamp((|g| - lo) / (hi - lo), 0, 1), |g| in data units per
  /// world unit. A linear ramp, not VTK's gradient opacity function: tauview has no table for it.
  vtkSetMacro(GradientOpacity, bool);
  vtkGetMacro(GradientOpacity, bool);
  vtkSetVector2Macro(GradientOpacityRange, double);
  vtkGetVector2Macro(GradientOpacityRange, double);

  /// This rank's own extent (without ghost planes) and the whole extent, in the input's index
  /// space. Not set (or whole empty): the input is the whole volume.
  void SetPieceExtents(const int own[6], const int whole[6]);

  /// Milliseconds tauview's renderer took for the last frame on this rank.
  vtkGetMacro(LastRenderMilliseconds, double);

protected:
  vtkTauviewVolumeMapper();
  ~vtkTauviewVolumeMapper() override;

  int Method = 1;
  double SampleDistance = 0.5;
  double Threshold = 0.0;
  double EarlyRayTermination = 0.004;
  bool EmptySpaceSkipping = true;
  int Threads = 0;
  int Light = 0;
  double LightAzimuth = 0.0;
  double LightElevation = 0.0;
  bool GradientOpacity = false;
  double GradientOpacityRange[2] = { 0.0, 1.0 };
  int OwnExtent[6] = { 0, -1, 0, -1, 0, -1 };
  int WholeExtent[6] = { 0, -1, 0, -1, 0, -1 };
  double LastRenderMilliseconds = 0.0;

private:
  vtkTauviewVolumeMapper(const vtkTauviewVolumeMapper&) = delete;
  void operator=(const vtkTauviewVolumeMapper&) = delete;

  class vtkInternals;
  vtkInternals* Internals;
};

#endif
