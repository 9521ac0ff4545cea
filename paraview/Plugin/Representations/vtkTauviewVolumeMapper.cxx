// [SECTION] The piece as a tauview volume (types, window)
// [SECTION] The transfer function and shading from the volume property
// [SECTION] Camera, screen rectangle and piece boxes
// [SECTION] Render
#include "vtkTauviewVolumeMapper.h"

#include "vtkCamera.h"
#include "vtkColorTransferFunction.h"
#include "vtkDataArray.h"
#include "vtkImageData.h"
#include "vtkMatrix3x3.h"
#include "vtkMatrix4x4.h"
#include "vtkObjectFactory.h"
#include "vtkOpenGLTauviewImageDisplay.h"
#include "vtkPiecewiseFunction.h"
#include "vtkPointData.h"
#include "vtkRenderer.h"
#include "vtkSmartPointer.h"
#include "vtkVolume.h"
#include "vtkVolumeProperty.h"

#include <glm/mat4x4.hpp>
#include <glm/vec4.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <memory>
#include <vector>

#include "camera.h"
#include "error.h"
#include "prepared_volume.h"
#include "render.h"
#include "transfer_function.h"
#include "volume.h"

namespace
{
constexpr double kInf = std::numeric_limits<double>::infinity();

// Voxel counts above which the redundant layout (8 bytes of each cell's corners per voxel for
// uint8) is not built: the plain layout is slower but takes no extra memory.
constexpr size_t kRedundantBytes = size_t(2) << 30;

bool LogEnabled()
{
  static const bool on = std::getenv("TAUVIEW_PARAVIEW_LOG") != nullptr;
  return on;
}
}

class vtkTauviewVolumeMapper::vtkInternals
{
public:
  // The piece as tauview sees it, rebuilt when the input or its scalars change.
  std::shared_ptr<const tauview::PreparedVolume> Volume;
  vtkMTimeType VolumeTime = 0;
  vtkDataArray* VolumeArray = nullptr;
  double FloatWindow[2] = { 0, 0 };  // float32: the range the samples were quantised over
  tauview::DataWindow Window;
  // The baked scene, rebuilt when the TF, the method, d or the threshold change.
  tauview::Scene Scene;
  bool HasScene = false;
  vtkMTimeType SceneTime = 0;
  int SceneMethod = -1;
  double SceneStep = 0, SceneThreshold = 0;
  bool SceneShade = false;
  std::unique_ptr<tauview::Renderer> Renderer;
  int RendererThreads = -1;
  tauview::Frame Frame;
  std::vector<unsigned char> Pixels;
  vtkSmartPointer<vtkOpenGLTauviewImageDisplay> Display;
  bool Warned = false;
};

vtkStandardNewMacro(vtkTauviewVolumeMapper);

vtkTauviewVolumeMapper::vtkTauviewVolumeMapper()
  : Internals(new vtkInternals)
{
}

vtkTauviewVolumeMapper::~vtkTauviewVolumeMapper()
{
  delete this->Internals;
}

void vtkTauviewVolumeMapper::SetPieceExtents(const int own[6], const int whole[6])
{
  if (std::equal(own, own + 6, this->OwnExtent) && std::equal(whole, whole + 6, this->WholeExtent))
  {
    return;
  }
  std::copy(own, own + 6, this->OwnExtent);
  std::copy(whole, whole + 6, this->WholeExtent);
  this->Modified();
}

void vtkTauviewVolumeMapper::ReleaseGraphicsResources(vtkWindow* w)
{
  if (this->Internals->Display)
  {
    this->Internals->Display->ReleaseGraphicsResources(w);
  }
}

// [SECTION] The piece as a tauview volume (types, window)

namespace
{
// uint8 and uint16 as they are, int16 shifted onto uint16 (exact), float32 quantised onto
// uint16 over `window` (the colour TF's range, the same on every rank, so that all pieces
// quantise alike). Returns false for other types.
bool MakeVolume(vtkDataArray* a, const int dims[3], const double spacing[3], const double window[2],
  tauview::Volume& v)
{
  v.dims = { dims[0], dims[1], dims[2] };
  v.spacing = { spacing[0], spacing[1], spacing[2] };
  const size_t n = v.voxel_count();
  if (size_t(a->GetNumberOfTuples()) != n)
  {
    return false;
  }
  switch (a->GetDataType())
  {
    case VTK_UNSIGNED_CHAR:
    {
      const auto* p = static_cast<const uint8_t*>(a->GetVoidPointer(0));
      v.source_type = tauview::SampleType::u8;
      v.data8.assign(p, p + n);
      return true;
    }
    case VTK_UNSIGNED_SHORT:
    {
      const auto* p = static_cast<const uint16_t*>(a->GetVoidPointer(0));
      v.source_type = tauview::SampleType::u16;
      v.is16 = true;
      v.data16.assign(p, p + n);
      return true;
    }
    case VTK_SHORT:
    {
      const auto* p = static_cast<const int16_t*>(a->GetVoidPointer(0));
      v.source_type = tauview::SampleType::i16;
      v.is16 = true;
      v.data16.resize(n);
      for (size_t i = 0; i < n; ++i)
      {
        v.data16[i] = uint16_t(int32_t(p[i]) + 32768);
      }
      v.value_offset = -32768.0;
      return true;
    }
    case VTK_FLOAT:
    {
      const auto* p = static_cast<const float*>(a->GetVoidPointer(0));
      v.source_type = tauview::SampleType::f32;
      v.is16 = true;
      v.data16.resize(n);
      const double lo = window[0], span = window[1] > window[0] ? window[1] - window[0] : 1.0;
      for (size_t i = 0; i < n; ++i)
      {
        const double q = std::isfinite(p[i]) ? (double(p[i]) - lo) / span * 65535.0 : 0.0;
        v.data16[i] = uint16_t(std::clamp(std::lround(q), 0L, 65535L));
      }
      v.value_scale = span / 65535.0;
      v.value_offset = lo;
      return true;
    }
    default:
      return false;
  }
}

// [SECTION] The transfer function and shading from the volume property

// The colour TF and scalar opacity sampled at the table's entries: VTK interpolates opacity
// linearly, tauview interpolates tau = -ln(1 - a) / unit linearly between points, so the two
// agree at every entry and differ in between by the curvature of ln(1 - a) over one entry.
tauview::TransferFunction SampleTf(vtkVolumeProperty* prop, const tauview::DataWindow& w, int entries)
{
  tauview::TransferFunction tf;
  tf.unit_distance = prop->GetScalarOpacityUnitDistance(0) > 0 ? prop->GetScalarOpacityUnitDistance(0) : 1.0;
  vtkPiecewiseFunction* pwf = prop->GetScalarOpacity(0);
  vtkColorTransferFunction* ctf = prop->GetRGBTransferFunction(0);
  tf.opacity.reserve(size_t(entries));
  tf.color.reserve(size_t(entries));
  for (int i = 0; i < entries; ++i)
  {
    const double s = w.lo + (w.hi - w.lo) * double(i) / double(entries - 1);
    const double a = pwf ? std::clamp(pwf->GetValue(s), 0.0, 0.999999) : 0.0;
    double rgb[3] = { 1, 1, 1 };
    if (ctf)
    {
      ctf->GetColor(s, rgb);
    }
    tf.opacity.push_back({ s, a });
    tf.color.push_back({ s, rgb[0], rgb[1], rgb[2] });
  }
  return tf;
}

// tauview's lighting from the volume property's (component 0), held to the ranges tauview
// accepts (coefficients [0, 10], power [1, 128]; ParaView's default power is 100). Gradient
// opacity needs finite 0 <= lo < hi, else it is off.
tauview::Shading ShadingFrom(vtkVolumeProperty* prop, int light, double azimuth, double elevation,
  bool gradientOpacity, const double range[2])
{
  tauview::Shading s;
  s.on = prop->GetShade(0) != 0;
  s.ambient = std::clamp(prop->GetAmbient(0), 0.0, 10.0);
  s.diffuse = std::clamp(prop->GetDiffuse(0), 0.0, 10.0);
  s.specular = std::clamp(prop->GetSpecular(0), 0.0, 10.0);
  s.specular_power = std::clamp(prop->GetSpecularPower(0), 1.0, 128.0);
  s.headlight = light == 0;
  s.light_azimuth = std::isfinite(azimuth) ? azimuth : 0.0;
  s.light_elevation = std::isfinite(elevation) ? elevation : 0.0;
  s.gradient_opacity = gradientOpacity && std::isfinite(range[0]) && std::isfinite(range[1]) &&
    range[0] >= 0 && range[1] > range[0];
  s.gradient_lo = s.gradient_opacity ? range[0] : 0.0;
  s.gradient_hi = s.gradient_opacity ? range[1] : 1.0;
  return s;
}

// [SECTION] Camera, screen rectangle and piece boxes

glm::dmat4 ToGlm(vtkMatrix4x4* m)
{
  glm::dmat4 g;
  for (int r = 0; r < 4; ++r)
  {
    for (int c = 0; c < 4; ++c)
    {
      g[c][r] = m->GetElement(r, c);
    }
  }
  return g;
}

glm::dmat4 Translate(const double t[3])
{
  glm::dmat4 g(1.0);
  g[3][0] = t[0], g[3][1] = t[1], g[3][2] = t[2];
  return g;
}
}

// [SECTION] Render

void vtkTauviewVolumeMapper::Render(vtkRenderer* ren, vtkVolume* vol)
{
  vtkInternals& in = *this->Internals;
  vtkImageData* input = vtkImageData::SafeDownCast(this->GetInput());
  if (!input || !ren || !vol)
  {
    return;
  }
  int dims[3];
  input->GetDimensions(dims);
  // An empty or one-plane piece has no cell to sample: it draws nothing (tauview's volumes need
  // two points per axis).
  if (dims[0] < 2 || dims[1] < 2 || dims[2] < 2)
  {
    if (LogEnabled())
    {
      int e[6];
      input->GetExtent(e);
      const bool empty = dims[0] < 1 || dims[1] < 1 || dims[2] < 1;
      std::fprintf(stderr, "tauview: %s piece (%d x %d x %d points, extent %d %d %d %d %d %d), nothing drawn\n",
        empty ? "empty" : "one-plane", dims[0], dims[1], dims[2], e[0], e[1], e[2], e[3], e[4], e[5]);
    }
    return;
  }
  int cellFlag = 0;
  vtkDataArray* scalars = vtkAbstractMapper::GetScalars(
    input, this->ScalarMode, this->ArrayAccessMode, this->ArrayId, this->ArrayName, cellFlag);
  if (!scalars || cellFlag || scalars->GetNumberOfComponents() != 1)
  {
    if (!in.Warned)
    {
      vtkWarningMacro("tauview renders one-component point scalars only");
      in.Warned = true;
    }
    return;
  }
  if (vtkMatrix3x3* dir = input->GetDirectionMatrix())
  {
    if (!dir->IsIdentity() && !in.Warned)
    {
      vtkWarningMacro("tauview ignores the image's direction matrix");
      in.Warned = true;
    }
  }
  vtkVolumeProperty* prop = vol->GetProperty();
  vtkColorTransferFunction* ctf = prop->GetRGBTransferFunction(0);
  double range[2] = { 0, 255 };
  if (ctf)
  {
    ctf->GetRange(range);
  }
  if (!(range[1] > range[0]))
  {
    range[1] = range[0] + 1;
  }

  try
  {
    // The volume.
    const bool isFloat = scalars->GetDataType() == VTK_FLOAT;
    const vtkMTimeType volumeTime = std::max(input->GetMTime(), scalars->GetMTime());
    if (!in.Volume || in.VolumeTime != volumeTime || in.VolumeArray != scalars ||
      (isFloat && (in.FloatWindow[0] != range[0] || in.FloatWindow[1] != range[1])))
    {
      tauview::Volume v;
      double spacing[3];
      input->GetSpacing(spacing);
      if (!MakeVolume(scalars, dims, spacing, range, v))
      {
        if (!in.Warned)
        {
          vtkWarningMacro("tauview renders uint8, uint16, int16 and float32 scalars only");
          in.Warned = true;
        }
        return;
      }
      in.Volume = std::make_shared<tauview::PreparedVolume>(std::move(v));
      in.VolumeTime = volumeTime;
      in.VolumeArray = scalars;
      in.FloatWindow[0] = range[0], in.FloatWindow[1] = range[1];
      in.HasScene = false;
    }
    // The tables: uint8 data index them by value (the CLI's [0, 255]); the others over the TF's
    // range (the CLI's --range).
    const tauview::Volume& tv = in.Volume->volume();
    tauview::DataWindow window;
    if (tv.source_type == tauview::SampleType::u8)
    {
      window = { 0, 255 };
    }
    else
    {
      window = { range[0], range[1] };
    }
    vtkMTimeType tfTime = prop->GetMTime();
    if (ctf)
    {
      tfTime = std::max(tfTime, ctf->GetMTime());
    }
    if (vtkPiecewiseFunction* pwf = prop->GetScalarOpacity(0))
    {
      tfTime = std::max(tfTime, pwf->GetMTime());
    }
    const tauview::Shading shading = ShadingFrom(
      prop, this->Light, this->LightAzimuth, this->LightElevation, this->GradientOpacity, this->GradientOpacityRange);
    if (!in.HasScene || in.SceneTime != tfTime || in.SceneMethod != this->Method || in.SceneShade != shading.on ||
      in.SceneStep != this->SampleDistance || in.SceneThreshold != this->Threshold ||
      in.Window.lo != window.lo || in.Window.hi != window.hi)
    {
      const int entries = tv.source_type == tauview::SampleType::u8 ? 256 : 1024;
      const tauview::Method method = static_cast<tauview::Method>(this->Method);
      std::optional<double> threshold;
      if (this->Threshold > 0)
      {
        threshold = this->Threshold;
      }
      const tauview::TransferFunction tf = SampleTf(prop, window, entries);
      in.Scene = tauview::make_scene(
        in.Volume, tf, method, this->SampleDistance, threshold, window, entries, shading.on);
      in.HasScene = true;
      in.SceneTime = tfTime;
      in.SceneMethod = this->Method;
      in.SceneStep = this->SampleDistance;
      in.SceneThreshold = this->Threshold;
      in.SceneShade = shading.on;
      in.Window = window;
    }

    // The piece's frame: tauview centres its box on the origin.
    double origin[3], spacing[3];
    int ext[6];
    input->GetOrigin(origin);
    input->GetSpacing(spacing);
    input->GetExtent(ext);
    double centre[3], dataLo[3], dataHi[3];
    for (int a = 0; a < 3; ++a)
    {
      dataLo[a] = origin[a] + spacing[a] * ext[2 * a];
      dataHi[a] = origin[a] + spacing[a] * ext[2 * a + 1];
      centre[a] = 0.5 * (dataLo[a] + dataHi[a]);
    }
    // The piece boxes, in the piece's frame: the whole volume's box fixes the sample positions,
    // the own extent (half-open; infinite where it meets the whole box's faces) the segments.
    const bool hasWhole = this->WholeExtent[1] >= this->WholeExtent[0] &&
      this->WholeExtent[3] >= this->WholeExtent[2] && this->WholeExtent[5] >= this->WholeExtent[4];
    const int* own = hasWhole ? this->OwnExtent : ext;
    const int* whole = hasWhole ? this->WholeExtent : ext;
    tauview::RenderOptions::Piece piece;
    double ownLo[3], ownHi[3];
    for (int a = 0; a < 3; ++a)
    {
      auto world = [&](int i) { return origin[a] + spacing[a] * i; };
      piece.whole_lo[a] = world(whole[2 * a]) - centre[a];
      piece.whole_hi[a] = world(whole[2 * a + 1]) - centre[a];
      ownLo[a] = world(own[2 * a]);
      ownHi[a] = world(own[2 * a + 1]);
      piece.own_lo[a] = own[2 * a] <= whole[2 * a] ? -kInf : ownLo[a] - centre[a];
      piece.own_hi[a] = own[2 * a + 1] >= whole[2 * a + 1] ? kInf : ownHi[a] - centre[a];
    }

    // The composite projection (IceT shifts it per rank) times the view and the prop's matrix,
    // from the piece's frame.
    int W = 0, H = 0, vx = 0, vy = 0;
    ren->GetTiledSizeAndOrigin(&W, &H, &vx, &vy);
    if (W <= 0 || H <= 0)
    {
      return;
    }
    vtkCamera* cam = ren->GetActiveCamera();
    const glm::dmat4 vp = ToGlm(cam->GetCompositeProjectionTransformMatrix(ren->GetTiledAspectRatio(), -1, 1)) *
      ToGlm(vol->GetMatrix()) * Translate(centre);
    const bool ortho = cam->GetParallelProjection() != 0;
    // The screen rectangle of the own box (all of the viewport when a corner is behind the eye).
    double x0 = 0, x1 = W, y0 = 0, y1 = H;  // pixels, y up from the bottom
    {
      double lo[2] = { kInf, kInf }, hi[2] = { -kInf, -kInf };
      bool behind = false;
      for (int k = 0; k < 8; ++k)
      {
        const glm::dvec4 p(((k & 1) ? ownHi[0] : ownLo[0]) - centre[0], ((k & 2) ? ownHi[1] : ownLo[1]) - centre[1],
          ((k & 4) ? ownHi[2] : ownLo[2]) - centre[2], 1.0);
        const glm::dvec4 c = vp * p;
        if (!(c.w > 1e-12))
        {
          behind = true;
          break;
        }
        for (int a = 0; a < 2; ++a)
        {
          lo[a] = std::min(lo[a], c[a] / c.w), hi[a] = std::max(hi[a], c[a] / c.w);
        }
      }
      if (!behind)
      {
        // One pixel of margin: the own box's edge samples reach half a pixel beyond its outline.
        x0 = std::max(0.0, std::floor((lo[0] + 1) * 0.5 * W) - 1), x1 = std::min(double(W), std::ceil((hi[0] + 1) * 0.5 * W) + 1);
        y0 = std::max(0.0, std::floor((lo[1] + 1) * 0.5 * H) - 1), y1 = std::min(double(H), std::ceil((hi[1] + 1) * 0.5 * H) + 1);
      }
    }
    if (!(x1 > x0 && y1 > y0))
    {
      return;
    }
    const int w = int(x1 - x0), h = int(y1 - y0);
    // The sub-frustum of that rectangle: NDC [nx0, nx1] x [ny0, ny1] onto [-1, 1]^2.
    const double nx0 = 2 * x0 / W - 1, nx1 = 2 * x1 / W - 1, ny0 = 2 * y0 / H - 1, ny1 = 2 * y1 / H - 1;
    glm::dmat4 crop(1.0);
    crop[0][0] = 2 / (nx1 - nx0), crop[3][0] = -(nx0 + nx1) / (nx1 - nx0);
    crop[1][1] = 2 / (ny1 - ny0), crop[3][1] = -(ny0 + ny1) / (ny1 - ny0);
    const tauview::Camera camera = tauview::from_inverse_view_projection(glm::inverse(crop * vp), ortho);

    tauview::RenderOptions o;
    o.method = static_cast<tauview::Method>(this->Method);
    o.width = w, o.height = h;
    o.ert = float(this->EarlyRayTermination);
    o.ess = this->EmptySpaceSkipping;
    o.threads = this->Threads;
    o.layout = tv.voxel_count() * (tv.is16 ? 16 : 8) <= kRedundantBytes ? tauview::Layout::redundant : tauview::Layout::plain;
    o.nominal = false;
    o.piece = piece;
    o.shading = shading;
    if (!in.Renderer || in.RendererThreads != this->Threads)
    {
      in.Renderer = std::make_unique<tauview::Renderer>(this->Threads);
      in.RendererThreads = this->Threads;
    }
    const auto start = std::chrono::steady_clock::now();
    in.Renderer->render(in.Scene, camera, o, in.Frame);
    this->LastRenderMilliseconds =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();

    // Premultiplied RGBA8, GL's row order (row 0 at the bottom). A colour above its alpha
    // (preint and preint-exact, without self-attenuation inside a segment, can give one: exact
    // emission-absorption never does) raises the alpha to it: IceT's 8-bit "over" adds without
    // saturating, and such a pixel would wrap around. Over a black background the image is
    // unchanged; behind it, a piece is attenuated by at most that approximation error more.
    in.Pixels.resize(size_t(w) * size_t(h) * 4);
    for (int y = 0; y < h; ++y)
    {
      const float* src = in.Frame.pixel(0, h - 1 - y);
      unsigned char* dst = in.Pixels.data() + size_t(y) * size_t(w) * 4;
      for (int x = 0; x < w; ++x, src += 4, dst += 4)
      {
        long a = std::lround(std::clamp(src[3], 0.0f, 1.0f) * 255.0f);
        for (int k = 0; k < 3; ++k)
        {
          const long c = std::lround(std::clamp(src[k], 0.0f, 1.0f) * 255.0f);
          dst[k] = static_cast<unsigned char>(c);
          a = std::max(a, c);
        }
        dst[3] = static_cast<unsigned char>(a);
      }
    }
    if (!in.Display)
    {
      in.Display = vtkSmartPointer<vtkOpenGLTauviewImageDisplay>::New();
    }
    in.Display->Draw(ren, vol, int(x0), int(y0), w, h, in.Pixels.data());
    if (LogEnabled())
    {
      std::fprintf(stderr, "tauview: extent %d %d %d %d %d %d own %d %d %d %d %d %d image %dx%d at %d,%d shade %d render %.2f ms\n",
        ext[0], ext[1], ext[2], ext[3], ext[4], ext[5], own[0], own[1], own[2], own[3], own[4], own[5], w, h,
        int(x0), int(y0), int(shading.on), this->LastRenderMilliseconds);
    }
  }
  catch (const tauview::Error& e)
  {
    vtkErrorMacro("tauview: " << e.what());
  }
}

void vtkTauviewVolumeMapper::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "Method: " << this->Method << "\n"
     << indent << "SampleDistance: " << this->SampleDistance << "\n"
     << indent << "Threshold: " << this->Threshold << "\n"
     << indent << "EarlyRayTermination: " << this->EarlyRayTermination << "\n"
     << indent << "EmptySpaceSkipping: " << this->EmptySpaceSkipping << "\n"
     << indent << "Threads: " << this->Threads << "\n"
     << indent << "Light: " << (this->Light ? "fixed" : "head") << " " << this->LightAzimuth << ", "
     << this->LightElevation << "\n"
     << indent << "GradientOpacity: " << this->GradientOpacity << " " << this->GradientOpacityRange[0] << ".."
     << this->GradientOpacityRange[1] << "\n";
}
