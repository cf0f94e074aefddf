#include "synth/interval_video.h"

#include <cmath>

#include <opencv2/core.hpp>

#include "media/video_encoder.h"
#include "render/skeleton_drawing.h"
#include "synth/gesture_synthesis.h"

namespace zsm::synth {

void write_interval_video(const std::string& path, const Array2D<double>& pose_data, const std::vector<float>& audio,
                          int sample_rate, double scale) {
  Mp4Settings settings;
  settings.width = 2 * static_cast<int>(std::lround(kFigureImageWidth * scale / 2));
  settings.height = 2 * static_cast<int>(std::lround(kFigureImageHeight * scale / 2));
  settings.fps = 15;
  settings.audio_sample_rate = sample_rate;
  Mp4Writer writer(path, settings);
  writer.add_audio(audio.data(), audio.size());
  SkeletonDrawStyle style;
  style.scale = scale;
  style.body_line_width = std::max(2, static_cast<int>(std::lround(8 * scale)));
  style.finger_line_width = std::max(1, static_cast<int>(std::lround(3 * scale)));
  style.joint_radius = std::max(2, static_cast<int>(std::lround(7 * scale)));
  cv::Mat frame(settings.height, settings.width, CV_8UC3);
  for (std::size_t t = 0; t < pose_data.rows; ++t) {
    frame.setTo(cv::Scalar(235, 235, 235));
    draw_pats_pose_frame(frame, pose_data, t, style, true);
    writer.add_frame(frame);
  }
  writer.finish();
}

}  // namespace zsm::synth
