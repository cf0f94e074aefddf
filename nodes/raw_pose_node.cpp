#include "nodes/raw_pose_node.h"

#include <algorithm>
#include <cstdio>
#include <exception>
#include <filesystem>

#include "core/error.h"
#include "media/video_frame_times.h"
#include "pose/main_speaker_tracking.h"
#include "pose/openpose_to_pats.h"
#include "pose/pose_gap_filling.h"
#include "pose/pose_resampling.h"
#include "storage/openpose_json.h"

namespace zsm {

RawPose RawPoseNode::operator()(const RawVideoJob& job) const {
  RawPose r;
  r.index = job.index;
  try {
    // Video timestamps, relative to the first frame: from the demuxer's packets, no pixel decoded
    // (the poses come from the JSON).
    VideoClock clock = read_video_clock(job.video_path);
    r.source_fps = clock.nominal_fps;
    r.width = clock.width;
    r.height = clock.height;
    std::vector<double> times = std::move(clock.frame_times);
    if (times.empty()) throw InputError(job.video_path, "has no decodable video frame");
    // Pose time 0 is the first packet's time, to which the audio and the words are aligned too.
    const double t0 = times.front();
    const auto files = list_openpose_frames_by_number(job.openpose_dir);  // "" where the numbering skips a frame
    const auto count_mismatch = [&](const std::string& decoding) {
      const auto skipped = static_cast<std::size_t>(std::count(files.begin(), files.end(), std::string()));
      return InputError(job.openpose_dir, "has " + std::to_string(files.size() - skipped) + " *_keypoints.json files" +
                                              (skipped ? " (and " + std::to_string(skipped) + " frame numbers without one)" : std::string()) +
                                              " but " + job.video_path + " has " + std::to_string(times.size()) + " frames" + decoding +
                                              ": rerun OpenPose on this video");
    };
    // Damaged packets keep their timestamps but decode to no frame, and OpenPose numbers the
    // frames it decodes: when the JSON are fewer, the decoded frames' times may be the ones to match.
    if (files.size() < times.size()) {
      std::vector<double> decoded = decoded_video_frame_times(job.video_path);
      if (decoded.size() == files.size() && decoded.size() < times.size()) {
        r.undecodable_frames = times.size() - decoded.size();
        times = std::move(decoded);
      } else {
        throw count_mismatch(decoded.size() != times.size() ? " (" + std::to_string(decoded.size()) + " of them decode)" : "");
      }
    } else if (files.size() > times.size()) {
      throw count_mismatch("");
    }
    if (times.empty()) throw InputError(job.video_path, "has no decodable video frame");
    for (std::size_t i = 1; i < times.size(); ++i)
      if (!(times[i] > times[i - 1]))
        throw InputError(job.video_path, "has video timestamps that do not increase (frame " + std::to_string(i) +
                                             "): remux it, e.g. ffmpeg -i in -c copy out.mp4");
    for (double& t : times) t -= t0;
    std::vector<OpenPoseFrame> frames;
    frames.reserve(files.size());
    std::string last_file;
    for (const auto& f : files) {
      if (f.empty()) {  // its file is missing: the frame has no detection, and the next file stays in its place
        frames.emplace_back();
        r.unreadable_frames.push_back(job.openpose_dir + ": the *_keypoints.json numbering skips a frame after " +
                                      std::filesystem::path(last_file).filename().string() + ": read as no detection");
        continue;
      }
      last_file = f;
      try {
        frames.push_back(read_openpose_frame(f));
      } catch (const InputError& e) {
        frames.emplace_back();  // no detection: a gap, filled like one
        r.unreadable_frames.push_back(e.what());
      }
    }
    r.source_frames = frames.size();
    if (static_cast<double>(r.unreadable_frames.size()) > options_.max_unreadable_share * static_cast<double>(frames.size())) {
      char share[32];
      std::snprintf(share, sizeof share, "%.0f %%", 100.0 * options_.max_unreadable_share);
      throw InputError(job.openpose_dir, std::to_string(r.unreadable_frames.size()) + " of its " +
                                             std::to_string(frames.size()) + " *_keypoints.json files cannot be read (more than " +
                                             share + ", --max-unreadable-frames; the first: " + r.unreadable_frames.front() +
                                             "): rerun OpenPose on this video");
    }

    // The video's first frames did not decode (damage at its start): they have no pose. A frame
    // with no detection at time 0 keeps the resampled poses starting where the audio starts.
    const std::size_t lead = times.front() > 1e-9 ? 1 : 0;
    if (lead) {
      frames.insert(frames.begin(), OpenPoseFrame{});
      times.insert(times.begin(), 0.0);
    }

    SpeakerTrackingOptions track;
    track.image_width = r.width;
    track.image_height = r.height;
    const std::vector<int> chosen = track_main_speaker(frames, track);
    for (std::size_t i = lead; i < chosen.size(); ++i) r.frames_without_speaker += chosen[i] < 0 ? 1 : 0;
    if (r.frames_without_speaker == r.source_frames)
      throw InputError(job.openpose_dir, "detects no person in any of its " + std::to_string(r.source_frames) +
                                             " frames");

    PoseSequence seq = map_openpose_track(frames, chosen, times);
    if (!any_hand_keypoints(frames, chosen)) {
      hand_roots_from_wrists(seq);
      r.hand_roots_from_wrists = true;
    }
    const GapFillReport filled = fill_pose_gaps(seq, GapFillOptions{options_.max_gap_seconds});
    r.frames_filled = filled.frames_filled;
    r.joints_filled = filled.joints_filled;
    r.pose = pose_sequence_to_pats(resample_pose_sequence(seq, options_.fps));
  } catch (const std::exception& e) {
    r.status = OutcomeStatus::from_exception(kName, e);
  }
  return r;
}

}  // namespace zsm
