#include "nodes/raw_interval_assembly_node.h"

#include <cstdio>
#include <exception>

#include "core/error.h"
#include "pose/pats_skeleton.h"
#include "pose/pose_normalization.h"
#include "text/word_piece_alignment.h"

namespace zsm {

RawAssembledInterval RawIntervalAssemblyNode::operator()(const RawVideoParts& parts) const {
  const auto& [job, audio, pose, text] = parts;
  RawAssembledInterval out;
  RawVideoOutcome& o = out.outcome;
  o.index = job.index;
  o.speaker = job.speaker;
  o.video_fn = job.video_fn;
  o.video_path = job.video_path;
  o.interval_id = job.interval_id;
  o.split = job.split;
  o.source_frames = pose.source_frames;
  o.frames_without_speaker = pose.frames_without_speaker;
  o.frames_filled = pose.frames_filled;
  o.joints_filled = pose.joints_filled;
  o.unreadable_frames = pose.unreadable_frames;
  o.undecodable_frames = pose.undecodable_frames;

  for (const OutcomeStatus* s : {&pose.status, &audio.status, &text.status})
    if (s->failed()) o.failures.push_back(*s);
  if (!o.failures.empty()) return out;
  if (!pose.pose) {
    o.failures.push_back(OutcomeStatus::failure(OutcomeStatus::Kind::kInternal, RawPoseNode::kName, "no pose computed"));
    return out;
  }

  try {
    PatsInterval iv;
    const PatsPoseArrays& p = *pose.pose;
    o.frames = p.data.rows;
    iv.pose_data = p.data;
    iv.pose_normalize = p.normalize;
    iv.pose_confidence = p.confidence;
    // PATS scales pose/normalize by the right shoulder's length (pose/pose_normalization.h).
    bool has_neck = false;
    const auto neck_x = static_cast<std::size_t>(pats_x_column(pats_joint::kNeck)), neck_y = static_cast<std::size_t>(pats_y_column(pats_joint::kNeck));
    for (std::size_t t = 0; t < p.data.rows && !has_neck; ++t) has_neck = p.data.at(t, neck_x) != 0 || p.data.at(t, neck_y) != 0;
    if (has_neck) {
      const ShoulderScaleSource shoulder = pats_shoulder_scale_source(p.data);
      if (shoulder == ShoulderScaleSource::kNone)
        throw InputError(job.openpose_dir, "no shoulder in any frame: pose/normalize cannot be put on PATS' scale "
                                           "(167 / the right shoulder's distance to the neck), so these poses would not "
                                           "compare with other speakers'");
      if (shoulder == ShoulderScaleSource::kLeft) {
        o.notes.push_back(job.openpose_dir + ": no right shoulder in any frame: pose/normalize is scaled by the left "
                                             "shoulder's distance to the neck (PATS uses the right one's)");
        iv.attributes["pose:normalize_scale"] = "the left shoulder (no right shoulder in any frame)";
      }
    }
    if (pose.hand_roots_from_wrists) {
      o.notes.push_back(job.openpose_dir + ": no hand keypoints in any frame (OpenPose run without --hand?): the hand roots (PATS joints " +
                        "10 and 31, which the model reads) are the body's wrists; the fingers are absent");
      iv.attributes["pose:hand_roots"] = "the body's wrists (no hand keypoints)";
    }
    auto absent = [&](const char* key, const std::string& why) {
      o.absent.push_back(std::string(key) + ": " + why);
      iv.attributes[std::string(key) + ":absent"] = why;
    };
    if (audio.status.absent()) {
      absent(pats_key::kLogMel400, audio.status.message);
      absent(pats_key::kLogMel512, audio.status.message);
    } else {
      iv.log_mel_400 = audio.log_mel_400;
      iv.log_mel_512 = audio.log_mel_512;
      out.speech = audio.speech;
    }
    iv.attributes[std::string(pats_key::kSilence) + ":absent"] = "not computed by the raw ingest";
    if (text.status.absent()) {
      absent(pats_key::kTextBert, text.status.message);
      absent(pats_key::kTextTokens, text.status.message);
    } else {
      // Timings of another recording, or in milliseconds: words after the video's end get no frame.
      const double seconds = static_cast<double>(o.frames) / kPatsFps;
      std::size_t past = 0, first_past = 0;
      for (std::size_t w = 0; w < text.words.size(); ++w)
        if (text.words[w].start > seconds + kWordsPastEndToleranceSeconds && past++ == 0) first_past = w;
      if (past > 0) {
        char times[160];
        std::snprintf(times, sizeof times, "%zu of the %zu words start after the video's end (%.2f s; the first, word %zu, at %.3f s)", past,
                      text.words.size(), seconds, first_past, text.words[first_past].start);
        if (2 * past > text.words.size())
          throw InputError(job.word_timings_path, std::string(times) + ": the timings do not fit the video (times in seconds? of this video?)");
        o.notes.push_back(job.word_timings_path + ": " + times + ": those words have no frame, no text");
      }
      AlignedText a = align_word_pieces(text.words, text.pieces.value(), o.frames, kPatsFps);
      iv.text_bert = std::move(a.bert);
      iv.text_tokens = std::move(a.tokens);
    }
    iv.attributes[std::string(pats_key::kTextW2v) + ":absent"] = "not computed by the raw ingest";
    iv.attributes["generator"] = "zsm-pipeline raw ingest";
    iv.attributes["source_video"] = job.video_fn;
    iv.attributes["source_openpose"] = job.openpose_dir;
    iv.attributes["source_fps"] = std::to_string(pose.source_fps);
    iv.attributes["pose:source_frames"] = std::to_string(pose.source_frames);
    iv.attributes["pose:frames_without_speaker"] = std::to_string(pose.frames_without_speaker);
    iv.attributes["pose:frames_filled"] = std::to_string(pose.frames_filled);
    if (pose.undecodable_frames) iv.attributes["pose:undecodable_video_frames"] = std::to_string(pose.undecodable_frames);
    if (audio.native_sample_rate > 0) iv.attributes["audio:native_sample_rate"] = std::to_string(audio.native_sample_rate);
    out.interval = std::move(iv);
  } catch (const std::exception& e) {
    o.failures.push_back(OutcomeStatus::from_exception(kName, e));
  }
  return out;
}

}  // namespace zsm
