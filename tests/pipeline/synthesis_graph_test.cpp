// The synthesis graph (pipeline/synthesis_graph.h) and its nodes on a small PATS corpus with an
// untrained model of PATS input sizes: many pairs in one graph give the files one pair at a time
// gives; bad pairs are recorded and the rest go on; the file's keys and attributes.
#include <H5Cpp.h>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <limits>
#include <map>

#include "core/error.h"
#include "model/interval_synthesis.h"
#include "model/trainer.h"
#include "model/zsmstm_runner.h"
#include "nodes/synthesized_interval.h"
#include "pipeline/synthesis_graph.h"
#include "pose/pose_normalization.h"
#include "storage/pats_h5.h"
#include "tests/support/pats_corpus_writer.h"
#include "tests/support/temp_dir.h"

namespace zsm {
namespace {

namespace fs = std::filesystem;

ModelConfig small_pats_config() {
  ModelConfig c = ModelConfig::cpu();
  c.name = "small";
  c.joints = {1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 31};
  c.speech_dim = 16;
  c.speech_layers = 1;
  c.speech_heads = 2;
  c.speech_ff_dim = 32;
  c.text_proj_dim = 16;
  c.style_lstm_layers = 1;
  c.style_lstm_hidden = 16;
  c.d_model = 16;
  c.decoder_ff_dim = 32;
  c.dis_hidden = 16;
  c.batch_size = 4;
  return c;
}

class SynthesisGraph : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    set_torch_threads(1);
    dir_ = new testing::TempDir("zsm_synthesis_graph");
    paths_ = testing::write_pats_corpus((*dir_ / "corpus").string(), {{"a1", "alice", "train", 200},
                                                                       {"a2", "alice", "train", 150},
                                                                       {"b1", "bob", "train", 40}});
    // A source whose text covers fewer frames than its pose (as real PATS files can).
    PatsInterval shortened = read_pats_interval(paths_[1]);
    shortened.text_bert->rows = 120;
    shortened.text_bert->values.resize(120 * shortened.text_bert->cols);
    short_text_ = (*dir_ / "short_text.h5").string();
    write_pats_interval(short_text_, shortened);
    TrainerOptions o;
    o.config = small_pats_config();
    std::vector<IntervalFeatures> train;
    for (const auto& p : paths_) train.push_back(load_interval_features(p, o.config));
    train[0].speaker = train[1].speaker = "alice";
    train[2].speaker = "bob";
    Trainer trainer(o, train, {});
    trainer.step();
    model_ = (*dir_ / "small.zsm").string();
    trainer.save(model_);
  }
  static void TearDownTestSuite() { delete dir_; }

  static SynthesisJob job(std::size_t index, std::size_t source, const std::string& style, const std::string& out) {
    SynthesisJob j;
    j.index = index;
    j.source_id = "src" + std::to_string(source);
    j.source_speaker = "alice";
    j.source_path = source < paths_.size() ? paths_[source] : (*dir_ / "gone.h5").string();
    j.style_spec = style;
    j.out_path = (*dir_ / out).string();
    return j;
  }

  static testing::TempDir* dir_;
  static std::vector<std::string> paths_;
  static std::string model_, short_text_;
};
testing::TempDir* SynthesisGraph::dir_ = nullptr;
std::vector<std::string> SynthesisGraph::paths_;
std::string SynthesisGraph::model_, SynthesisGraph::short_text_;

SynthesisStyleFn styles_for(const ZsmstmRunner& runner) {
  return [dim = runner.style_dim()](const SynthesisJob& j) -> std::vector<float> {
    if (j.style_spec == "calm") return std::vector<float>(dim, 0.1f);
    if (j.style_spec == "lively") {
      std::vector<float> v(dim);
      for (std::size_t k = 0; k < dim; ++k) v[k] = std::sin(static_cast<float>(k));
      return v;
    }
    throw Error("no speaker \"" + j.style_spec + "\" in the style bank");
  };
}

TEST_F(SynthesisGraph, ManyPairsGiveWhatOnePairAtATimeGivesAndBadPairsAreRecorded) {
  const ZsmstmRunner runner(model_);
  std::vector<SynthesisJob> jobs = {job(0, 0, "calm", "many/0.h5"),   job(1, 1, "lively", "many/1.h5"),
                                    job(2, 2, "nobody", "many/2.h5"), job(3, 2, "lively", "many/3.h5"),
                                    job(4, 9, "calm", "many/4.h5"),   job(5, 0, "lively", "many/5.h5")};
  SynthesisGraphOptions options;
  options.jobs = 2;
  options.batch_pairs = 3;
  options.max_windows = 4;
  options.progress = false;
  const auto report = run_synthesis_graph(runner, jobs, styles_for(runner), options);
  ASSERT_EQ(report.outcomes.size(), 6u);
  EXPECT_EQ(report.ok, 4u);
  EXPECT_EQ(report.failed, 2u);
  EXPECT_EQ(report.outcomes[2].failed, SynthesisStage::kStyle);
  EXPECT_NE(report.outcomes[2].reason.find("nobody"), std::string::npos);
  EXPECT_EQ(report.outcomes[4].failed, SynthesisStage::kSource);
  EXPECT_NE(report.outcomes[4].reason.find("gone.h5"), std::string::npos);
  EXPECT_FALSE(fs::exists(jobs[2].out_path));
  EXPECT_FALSE(fs::exists(jobs[4].out_path));
  EXPECT_EQ(report.outcomes[0].frames, 200u);
  EXPECT_EQ(report.outcomes[3].frames, 40u);  // shorter than one window

  for (std::size_t i : {0u, 1u, 3u, 5u}) {
    SynthesisJob alone = jobs[i];
    alone.index = 0;
    alone.out_path = (*dir_ / ("alone_" + std::to_string(i) + ".h5")).string();
    options.jobs = 1;
    options.batch_pairs = 1;
    options.max_windows = 32;
    const auto r = run_synthesis_graph(runner, {alone}, styles_for(runner), options);
    ASSERT_EQ(r.ok, 1u) << r.outcomes.front().reason;
    const auto a = read_pats_interval(alone.out_path), b = read_pats_interval(jobs[i].out_path);
    ASSERT_EQ(a.pose_normalize->values.size(), b.pose_normalize->values.size());
    for (std::size_t k = 0; k < a.pose_normalize->values.size(); ++k)
      ASSERT_NEAR(a.pose_normalize->values[k], b.pose_normalize->values[k], 1e-3) << "pair " << i << " value " << k;
  }
  // Different styles give different gestures for the same source.
  const auto calm = read_pats_interval(jobs[0].out_path), lively = read_pats_interval(jobs[5].out_path);
  double diff = 0;
  for (std::size_t k = 0; k < calm.pose_normalize->values.size(); ++k) diff += std::abs(calm.pose_normalize->values[k] - lively.pose_normalize->values[k]);
  EXPECT_GT(diff, 0.0);
}

TEST_F(SynthesisGraph, OutputFileHoldsTheSourcesAudioAndTextAndAPoseInItsPixelFrame) {
  const ZsmstmRunner runner(model_);
  SynthesisGraphOptions options;
  options.progress = false;
  auto j = job(0, 0, "lively", "out/one.h5");
  j.style_scale = 1.5;
  const auto report = run_synthesis_graph(runner, {j}, styles_for(runner), options);
  ASSERT_EQ(report.ok, 1u) << report.outcomes.front().reason;
  const auto out = read_pats_interval(j.out_path), src = read_pats_interval(paths_[0]);
  ASSERT_TRUE(out.pose_data && out.pose_normalize);
  EXPECT_EQ(out.pose_data->rows, 200u);
  EXPECT_FALSE(out.pose_confidence.has_value());
  EXPECT_EQ(out.log_mel_400->values, src.log_mel_400->values);
  EXPECT_EQ(out.log_mel_512->values, src.log_mel_512->values);
  EXPECT_EQ(*out.silence, *src.silence);
  EXPECT_EQ(out.text_bert->values, src.text_bert->values);
  // pose/data is pose/normalize in the source's frame: its neck, its shoulder scale per frame.
  const auto expected = pats_normalized_to_source_pixels(*out.pose_normalize, *src.pose_data);
  for (std::size_t k = 0; k < expected.values.size(); ++k) ASSERT_NEAR(out.pose_data->values[k], expected.values[k], 1e-9);
  EXPECT_EQ(out.pose_normalize->at(7, 0), src.pose_data->at(7, 0));  // the source's neck
  const auto& at = out.attributes;
  EXPECT_EQ(at.at("generator"), kSynthesisGenerator);
  EXPECT_EQ(at.at("source_interval"), "src0");
  EXPECT_EQ(at.at("style_spec"), "lively");
  EXPECT_EQ(at.at("style_scale"), "1.5");
  EXPECT_EQ(at.at("checkpoint"), runner.info().content_hash);
  EXPECT_EQ(at.at("windowing"), "segment 64, warm-up 16, cross-fade 16, hop 32");
  EXPECT_EQ(at.at("frames"), "200");
  EXPECT_FALSE(fs::exists(j.out_path + ".tmp"));
}

TEST_F(SynthesisGraph, TextShorterThanPoseSynthesizesTheFramesTextCoversAndSaysSo) {
  const ZsmstmRunner runner(model_);
  SynthesisGraphOptions options;
  options.progress = false;
  auto j = job(0, 0, "calm", "out/short_text.h5");
  j.source_path = short_text_;
  const auto report = run_synthesis_graph(runner, {j}, styles_for(runner), options);
  ASSERT_EQ(report.ok, 1u) << report.outcomes.front().reason;
  EXPECT_EQ(report.outcomes[0].frames, 120u);
  EXPECT_EQ(report.outcomes[0].source_frames, 150u);
  EXPECT_NE(report.outcomes[0].note.find("covers 120 of 150"), std::string::npos) << report.outcomes[0].note;
  const auto out = read_pats_interval(j.out_path);
  EXPECT_EQ(out.pose_normalize->rows, 120u);
  EXPECT_NE(out.attributes.at("note").find("120 of 150"), std::string::npos);
}

// A key the model does not read that ingest left out (text/w2v of the wrong rank) is left out of
// the output too, and said; a damaged text/bert, which it reads, fails the pair with its problem.
TEST_F(SynthesisGraph, ADamagedKeyTheModelDoesNotReadIsLeftOutAndSaid) {
  const ZsmstmRunner runner(model_);
  SynthesisGraphOptions options;
  options.progress = false;
  const auto damaged = [&](const char* key, const std::string& name) {
    PatsInterval iv = read_pats_interval(paths_[1]);
    if (std::string(key) == pats_key::kTextW2v) iv.text_w2v.reset();
    else iv.text_bert.reset();
    const std::string path = (*dir_ / name).string();
    write_pats_interval(path, iv);
    H5::H5File file(path, H5F_ACC_RDWR);
    const hsize_t dims[1] = {150};
    const std::vector<double> values(150, 0.5);
    file.createDataSet(key, H5::PredType::NATIVE_DOUBLE, H5::DataSpace(1, dims)).write(values.data(), H5::PredType::NATIVE_DOUBLE);
    return path;
  };
  auto j = job(0, 0, "calm", "out/w2v_left_out.h5");
  j.source_path = damaged(pats_key::kTextW2v, "w2v_1d.h5");
  {  // and a NaN in its log_mel_512, which ingest leaves out too
    PatsInterval iv = read_pats_interval(j.source_path, {pats_key::kPoseData, pats_key::kPoseNormalize, pats_key::kLogMel400,
                                                         pats_key::kLogMel512, pats_key::kTextBert, pats_key::kTextTokens,
                                                         pats_key::kSilence, pats_key::kPoseConfidence});
    iv.log_mel_512->at(3, 2) = std::numeric_limits<float>::quiet_NaN();
    H5::H5File file(j.source_path, H5F_ACC_RDWR);
    ASSERT_GE(H5Ldelete(file.getId(), pats_key::kLogMel512, H5P_DEFAULT), 0);
    const hsize_t dims[2] = {iv.log_mel_512->rows, iv.log_mel_512->cols};
    file.createDataSet(pats_key::kLogMel512, H5::PredType::NATIVE_FLOAT, H5::DataSpace(2, dims))
        .write(iv.log_mel_512->values.data(), H5::PredType::NATIVE_FLOAT);
  }
  auto bad_bert = job(1, 0, "calm", "out/bert_1d.h5");
  bad_bert.source_path = damaged(pats_key::kTextBert, "bert_1d.h5");
  const auto report = run_synthesis_graph(runner, {j, bad_bert}, styles_for(runner), options);
  ASSERT_EQ(report.ok, 1u);
  EXPECT_EQ(report.outcomes[0].note,
            "text/w2v unreadable, left out: text/w2v has shape (150,), expected 2 dimensions; audio/log_mel_512 unreadable, left out: "
            "audio/log_mel_512 has 1 NaN or infinite value (first at row 3, column 2)");
  const auto out = read_pats_interval(j.out_path);
  EXPECT_FALSE(out.text_w2v.has_value());
  EXPECT_FALSE(out.log_mel_512.has_value());
  EXPECT_TRUE(out.text_tokens.has_value());
  EXPECT_EQ(out.attributes.at("note"), report.outcomes[0].note);
  EXPECT_NE(report.outcomes[1].reason.find("text/bert has shape (150,), expected 2 dimensions"), std::string::npos)
      << report.outcomes[1].reason;
  EXPECT_FALSE(fs::exists(bad_bert.out_path));
}

}  // namespace
}  // namespace zsm
