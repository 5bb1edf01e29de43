//! Videos written by bdmp decode as written: APNG (frame count, size, delays, pixels), GIF
//! (frame count), MP4 (frame count by ffprobe); a missing ffmpeg, unknown formats and Ctrl-C
//! fail clearly and leave no file.

use bdmp::video::{FrameRate, VideoError, VideoWriter};
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn temp_dir(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("bdmp-video-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("temp dir");
    dir
}

/// A frame with thousands of colours (GIF must quantise) that differs from frame to frame.
fn synthetic_frame(width: u32, height: u32, index: u32) -> Vec<u8> {
    let mut rgba = Vec::with_capacity(4 * (width * height) as usize);
    for y in 0..height {
        for x in 0..width {
            let r = (255 * x / width.max(1)) as u8;
            let g = (255 * y / height.max(1)) as u8;
            let b = (index * 37 % 256) as u8;
            rgba.extend_from_slice(&[r, g, b, 255]);
        }
    }
    rgba
}

fn write_video(path: &Path, fps: f64, frames: u32, width: u32, height: u32) -> u64 {
    let mut video = VideoWriter::create(path, FrameRate::new(fps).expect("rate")).expect("create");
    for i in 0..frames {
        video.push_frame(width, height, &synthetic_frame(width, height, i)).expect("push");
    }
    video.finish().expect("finish")
}

fn write_frame_files(dir: &Path, frames: u32, width: u32, height: u32) {
    std::fs::create_dir_all(dir).expect("frames dir");
    for i in 0..frames {
        let file = std::fs::File::create(dir.join(format!("frame_{i:05}.png"))).expect("frame file");
        let mut encoder = png::Encoder::new(std::io::BufWriter::new(file), width, height);
        encoder.set_color(png::ColorType::Rgba);
        encoder.set_compression(png::Compression::Fast);
        let mut writer = encoder.write_header().expect("png header");
        writer.write_image_data(&synthetic_frame(width, height, i)).expect("png data");
        writer.finish().expect("png end");
    }
}

fn bdmp(args: &[&str], path_env: Option<&str>) -> Output {
    let mut command = Command::new(env!("CARGO_BIN_EXE_bdmp"));
    command.args(args);
    if let Some(path) = path_env {
        command.env("PATH", path);
    }
    command.output().expect("run bdmp")
}

/// Names in `dir`, sorted.
fn names(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(dir)
        .expect("list")
        .map(|e| e.expect("entry").file_name().to_string_lossy().into_owned())
        .collect();
    v.sort();
    v
}

fn ffmpeg_available() -> bool {
    let found = Command::new("ffprobe").arg("-version").output().is_ok_and(|o| o.status.success());
    assert!(
        found || std::env::var_os("BDMP_NO_FFMPEG").is_some(),
        "ffmpeg/ffprobe are not on PATH: install the Debian package `ffmpeg` (apt-get install ffmpeg; .ci/run does), \
         or set BDMP_NO_FFMPEG=1 to skip the MP4 checks knowingly"
    );
    found
}

#[test]
fn apng_decodes_with_frame_count_size_delays_and_exact_pixels() {
    let dir = temp_dir("apng");
    let path = dir.join("review.png");
    let (frames, width, height) = (7, 33, 17);
    assert_eq!(write_video(&path, 7.5, frames, width, height), u64::from(frames), "frames written");
    assert_eq!(names(&dir), ["review.png"], "only the final file remains");

    let file = std::fs::File::open(&path).expect("open");
    let mut reader = png::Decoder::new(std::io::BufReader::new(file)).read_info().expect("png header");
    let actl = reader.info().animation_control.expect("acTL: an animated PNG");
    assert_eq!(actl.num_frames, frames, "acTL frame count patched to the frames written");
    assert_eq!(actl.num_plays, 0, "loops forever");
    assert_eq!((reader.info().width, reader.info().height), (width, height), "size");
    let mut buf = vec![0; reader.output_buffer_size().expect("size")];
    for i in 0..frames {
        reader.next_frame(&mut buf).expect("frame decodes");
        let fctl = reader.info().frame_control.expect("fcTL for every frame");
        assert_eq!((fctl.width, fctl.height), (width, height), "frame {i} covers the image");
        assert_eq!((fctl.delay_num, fctl.delay_den), (2, 15), "frame {i}: 7.5 frames/s is 2/15 s a frame");
        assert_eq!(buf, synthetic_frame(width, height, i), "frame {i} is lossless");
    }
    // Exactly `frames` fcTL chunks in the file.
    let bytes = std::fs::read(&path).expect("read");
    let fctl_count = bytes.windows(4).filter(|w| w == b"fcTL").count();
    assert_eq!(fctl_count, frames as usize, "one fcTL per frame");
    std::fs::remove_dir_all(&dir).expect("clean up");
}

#[test]
fn gif_decodes_with_frame_count_size_and_delay() {
    let dir = temp_dir("gif");
    let path = dir.join("review.gif");
    let (frames, width, height) = (6, 40, 30);
    write_video(&path, 10.0, frames, width, height);
    assert_eq!(names(&dir), ["review.gif"], "only the final file remains");
    let mut options = gif::DecodeOptions::new();
    options.set_color_output(gif::ColorOutput::RGBA);
    let mut decoder = options.read_info(std::fs::File::open(&path).expect("open")).expect("gif header");
    assert_eq!((decoder.width(), decoder.height()), (40, 30), "size");
    let mut count = 0;
    while let Some(frame) = decoder.read_next_frame().expect("frame decodes") {
        assert_eq!(frame.delay, 10, "10 frames/s is 10 cs a frame");
        count += 1;
    }
    assert_eq!(count, frames, "frame count");
    std::fs::remove_dir_all(&dir).expect("clean up");
}

#[test]
fn mp4_has_the_frame_count_by_ffprobe_and_odd_sizes_are_padded() {
    if !ffmpeg_available() {
        return;
    }
    let dir = temp_dir("mp4");
    let path = dir.join("review.mp4");
    write_video(&path, 10.0, 12, 33, 17);
    assert_eq!(names(&dir), ["review.mp4"], "only the final file remains");
    let probe = Command::new("ffprobe")
        .args(["-v", "error", "-count_frames", "-select_streams", "v:0"])
        .args(["-show_entries", "stream=nb_read_frames,width,height,codec_name,pix_fmt,r_frame_rate", "-of"])
        .args(["default=noprint_wrappers=1"])
        .arg(&path)
        .output()
        .expect("ffprobe");
    let text = String::from_utf8_lossy(&probe.stdout);
    assert!(probe.status.success(), "ffprobe: {}", String::from_utf8_lossy(&probe.stderr));
    for line in
        ["codec_name=h264", "width=34", "height=18", "pix_fmt=yuv420p", "r_frame_rate=10/1", "nb_read_frames=12"]
    {
        assert!(text.lines().any(|l| l == line), "ffprobe says {line}: {text}");
    }
    std::fs::remove_dir_all(&dir).expect("clean up");
}

#[test]
fn mp4_without_ffmpeg_on_path_fails_naming_the_package_and_other_formats() {
    let dir = temp_dir("noffmpeg");
    write_frame_files(&dir.join("frames"), 2, 8, 8);
    let empty_path = dir.join("empty-bin");
    std::fs::create_dir_all(&empty_path).expect("empty PATH folder");
    let out = dir.join("review.mp4");
    let output = bdmp(
        &["video", dir.join("frames").to_str().expect("utf-8"), "-o", out.to_str().expect("utf-8")],
        Some(empty_path.to_str().expect("utf-8")),
    );
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert!(!output.status.success(), "fails: {stderr}");
    for needle in ["ffmpeg", "not on PATH", "Debian package `ffmpeg`", "apt-get install ffmpeg", ".png", ".gif"] {
        assert!(stderr.contains(needle), "the error says {needle:?}: {stderr}");
    }
    assert_eq!(names(&dir), ["empty-bin", "frames"], "no video and no temporary file");
    std::fs::remove_dir_all(&dir).expect("clean up");
}

#[test]
fn unknown_extension_lists_the_formats() {
    let dir = temp_dir("ext");
    let e = VideoWriter::create(&dir.join("a.avi"), FrameRate::PAPER_REAL_TIME).expect_err("avi is refused");
    assert!(matches!(e, VideoError::UnknownFormat { .. }), "kind: {e}");
    let text = e.to_string();
    assert!(text.contains(".png") && text.contains(".gif") && text.contains(".mp4"), "lists formats: {text}");
    assert!(names(&dir).is_empty(), "nothing created");
    std::fs::remove_dir_all(&dir).expect("clean up");
}

#[test]
fn a_dropped_or_failing_writer_leaves_no_file() {
    let dir = temp_dir("drop");
    for name in ["a.png", "a.gif"] {
        let mut video = VideoWriter::create(&dir.join(name), FrameRate::PAPER_REAL_TIME).expect("create");
        video.push_frame(4, 4, &synthetic_frame(4, 4, 0)).expect("first frame");
        let e = video.push_frame(5, 4, &synthetic_frame(5, 4, 1)).expect_err("a frame of another size");
        assert!(matches!(e, VideoError::FrameSizeChanged { index: 1, .. }), "{name}: {e}");
        let e = video.push_frame(4, 4, &[0; 7]).expect_err("a short buffer");
        assert!(matches!(e, VideoError::FrameBuffer { expected: 64, actual: 7, .. }), "{name}: {e}");
        drop(video);
        assert!(names(&dir).is_empty(), "{name}: dropped unfinished, nothing left: {:?}", names(&dir));
        let empty = VideoWriter::create(&dir.join(name), FrameRate::PAPER_REAL_TIME).expect("create");
        assert!(matches!(empty.finish(), Err(VideoError::NoFrames { .. })), "{name}: no frames, an error");
        assert!(names(&dir).is_empty(), "{name}: nothing written without frames");
    }
    std::fs::remove_dir_all(&dir).expect("clean up");
}

#[test]
fn bdmp_video_plays_in_real_time_from_the_runs_metrics_and_quiet_prints_no_progress() {
    let dir = temp_dir("cli");
    write_frame_files(&dir.join("frames"), 3, 10, 6);
    std::fs::write(dir.join("metrics.json"), r#"{"planner": {"period_s": 0.05}}"#).expect("metrics");
    let out = dir.join("v.png");
    let frames = dir.join("frames");
    let args = ["video", frames.to_str().expect("utf-8"), "-o", out.to_str().expect("utf-8")];
    let output = bdmp(&args, None);
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert!(output.status.success(), "bdmp video: {stderr}");
    assert!(stderr.contains("encoding: 3 frames, done"), "progress lines when not a terminal: {stderr}");
    let stdout = String::from_utf8_lossy(&output.stdout);
    assert!(stdout.contains("3 frames, 10x6, 20 frames/s"), "real time from metrics.json: {stdout}");
    let reader =
        png::Decoder::new(std::io::BufReader::new(std::fs::File::open(&out).expect("open"))).read_info().expect("png");
    let fctl = reader.info().frame_control.expect("fcTL");
    assert_eq!((fctl.delay_num, fctl.delay_den), (1, 20), "1/20 s a frame");

    let quiet = bdmp(&["--quiet", "video", args[1], "-o", args[3], "--fps", "5"], None);
    assert!(quiet.status.success(), "quiet run");
    assert!(quiet.stderr.is_empty(), "--quiet: nothing on stderr: {}", String::from_utf8_lossy(&quiet.stderr));
    std::fs::remove_dir_all(&dir).expect("clean up");
}

#[test]
fn run_video_streams_one_frame_per_drawn_period() {
    let dir = temp_dir("runvideo");
    let out = dir.join("run");
    let scenario = concat!(env!("CARGO_MANIFEST_DIR"), "/scenarios/single_disc.toml");
    let video = dir.join("v.png");
    let output = bdmp(
        &[
            "run",
            scenario,
            "--out",
            out.to_str().expect("utf-8"),
            "--size",
            "320x160",
            "--every",
            "10",
            "--video",
            video.to_str().expect("utf-8"),
        ],
        None,
    );
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert!(output.status.success(), "run --video succeeds: {stderr}");
    let rows = std::fs::read_to_string(out.join("trajectory.csv")).expect("trajectory").lines().count() - 2;
    let periods = rows; // one robot: one row per period plus the final row, less the header
    let decoder = png::Decoder::new(std::io::BufReader::new(std::fs::File::open(&video).expect("video")));
    let reader = decoder.read_info().expect("an APNG");
    let info = reader.info();
    let frames = info.animation_control().expect("animated").num_frames as usize;
    assert_eq!(frames, periods.div_ceil(10), "one frame every 10th of {periods} periods");
    assert_eq!((info.width, info.height), (320, 160), "frame size");
    let bad = bdmp(&["run", scenario, "--video", "v.webm"], None);
    assert!(String::from_utf8_lossy(&bad.stderr).contains(".gif"), "an unknown extension lists the formats");
    std::fs::remove_dir_all(&dir).expect("clean up");
}

/// Wait until `tmp` exists (the child has started writing), send SIGINT, and check that the
/// child exits with 130 saying it was interrupted.
fn interrupt_once_file_appears(mut child: std::process::Child, tmp: &Path, what: &str) {
    let start = std::time::Instant::now();
    while !tmp.exists() {
        assert!(start.elapsed().as_secs() < 60, "the temporary file {} never appeared", tmp.display());
        assert!(child.try_wait().expect("poll").is_none(), "{what} ended before it could be interrupted");
        std::thread::sleep(std::time::Duration::from_millis(2));
    }
    let status = Command::new("kill").args(["-INT", &child.id().to_string()]).status().expect("kill -INT");
    assert!(status.success(), "signal sent");
    let output = child.wait_with_output().expect("wait");
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert_eq!(output.status.code(), Some(130), "exit status 130 after Ctrl-C: {stderr}");
    assert!(stderr.contains("interrupted"), "says it was interrupted: {stderr}");
}

#[test]
fn ctrl_c_during_bdmp_video_leaves_no_final_and_no_temporary_file() {
    let dir = temp_dir("sigint");
    let frames = dir.join("frames");
    write_frame_files(&frames, 400, 200, 150);
    let out_dir = dir.join("out");
    std::fs::create_dir_all(&out_dir).expect("out dir");
    let out = out_dir.join("v.gif");
    let child = Command::new(env!("CARGO_BIN_EXE_bdmp"))
        .args(["video", frames.to_str().expect("utf-8"), "-o", out.to_str().expect("utf-8")])
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .expect("spawn bdmp video");
    // Wait until encoding has begun (its temporary file exists), then interrupt.
    let tmp = out_dir.join(format!("v.gif.tmp{}", child.id()));
    interrupt_once_file_appears(child, &tmp, "bdmp video");
    assert!(names(&out_dir).is_empty(), "no video and no temporary file: {:?}", names(&out_dir));
    std::fs::remove_dir_all(&dir).expect("clean up");
}

#[test]
fn ctrl_c_during_bdmp_run_leaves_no_output_file() {
    let dir = temp_dir("sigint-run");
    // A robot too slow to arrive: the run would last 10^6 periods.
    let scenario = dir.join("slow.toml");
    std::fs::write(
        &scenario,
        "name = \"slow\"\nduration_s = 100000.0\n[[robots]]\nname = \"R1\"\nstart = [0.0, 0.0]\ngoal = [6.0, 0.0]\n\
         max_speed_mps = 0.0001\n",
    )
    .expect("scenario");
    let out = dir.join("out");
    let child = Command::new(env!("CARGO_BIN_EXE_bdmp"))
        .args(["run", scenario.to_str().expect("utf-8"), "--out", out.to_str().expect("utf-8")])
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .expect("spawn bdmp run");
    let tmp = out.join(format!("trajectory.csv.tmp{}", child.id()));
    interrupt_once_file_appears(child, &tmp, "bdmp run");
    assert!(names(&out).is_empty(), "no output and no temporary file: {:?}", names(&out));
    std::fs::remove_dir_all(&dir).expect("clean up");
}
