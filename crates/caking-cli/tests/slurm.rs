//! A real Slurm: starts munged, slurmctld and slurmd with a generated single-node
//! configuration in a temporary folder, runs a four-run campaign with `--executor slurm`
//! (one job array), waits on the run manifests, collects, and checks the tables against
//! the local executor's, byte for byte; stops the daemons it started, by their process ids.
//! It needs root and Debian's `slurm-wlm` and `munge` (the `.ci/slurm` script installs them
//! and sets `CAKING_SLURM_TEST=1`); without them it says why it skipped (`SKIPPED (slurm)`).

use std::fs::File;
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Output, Stdio};
use std::time::{Duration, Instant};

#[allow(dead_code)]
mod common;

fn caking() -> Command {
    Command::new(env!("CARGO_BIN_EXE_caking"))
}

fn text(o: &Output) -> String {
    format!(
        "{}{}",
        String::from_utf8_lossy(&o.stdout),
        String::from_utf8_lossy(&o.stderr)
    )
}

/// The daemons this test started; dropped in reverse order, each sent SIGTERM by its pid,
/// then SIGKILL if it has not ended within 10 s.
struct Daemons(Vec<(&'static str, Child)>);

impl Drop for Daemons {
    fn drop(&mut self) {
        while let Some((name, mut child)) = self.0.pop() {
            let _ = Command::new("kill")
                .args(["-TERM", &child.id().to_string()])
                .status();
            let t = Instant::now();
            while child.try_wait().ok().flatten().is_none() && t.elapsed() < Duration::from_secs(10) {
                std::thread::sleep(Duration::from_millis(50));
            }
            if child.try_wait().ok().flatten().is_none() {
                eprintln!("{name} did not stop on SIGTERM: killed");
                let _ = child.kill();
                let _ = child.wait();
            }
        }
    }
}

fn tail(path: &Path) -> String {
    let t = std::fs::read_to_string(path).unwrap_or_default();
    let lines: Vec<&str> = t.lines().collect();
    lines[lines.len().saturating_sub(8)..].join("\n")
}

fn spawn(d: &mut Daemons, name: &'static str, cmd: &mut Command, log: &Path) -> Result<(), String> {
    let f = File::create(log).map_err(|e| format!("{}: {e}", log.display()))?;
    let f2 = f.try_clone().map_err(|e| e.to_string())?;
    let child = cmd
        .stdin(Stdio::null())
        .stdout(Stdio::from(f))
        .stderr(Stdio::from(f2))
        .spawn()
        .map_err(|e| format!("cannot start {name}: {e} (is slurm-wlm / munge installed?)"))?;
    d.0.push((name, child));
    Ok(())
}

fn wait_for(what: &str, secs: u64, mut ready: impl FnMut() -> bool) -> Result<(), String> {
    let t = Instant::now();
    while !ready() {
        if t.elapsed() > Duration::from_secs(secs) {
            return Err(format!("{what} not ready after {secs} s"));
        }
        std::thread::sleep(Duration::from_millis(200));
    }
    Ok(())
}

/// Starts munged, slurmctld and slurmd on this host with configuration and state in
/// `dir`; returns the daemons and the `SLURM_CONF` path, or why they did not start.
fn start(dir: &Path) -> Result<(Daemons, PathBuf), String> {
    let uid = Command::new("id")
        .arg("-u")
        .output()
        .map_err(|e| format!("id -u: {e}"))?;
    if String::from_utf8_lossy(&uid.stdout).trim() != "0" {
        return Err("not root: slurmd and munged need root".into());
    }
    let munge = dir.join("munge");
    std::fs::create_dir_all(&munge).map_err(|e| e.to_string())?;
    let key = munge.join("munge.key");
    let made = Command::new("mungekey")
        .arg("--create")
        .arg(format!("--keyfile={}", key.display()))
        .output();
    if !made.as_ref().is_ok_and(|o| o.status.success()) {
        return Err(format!(
            "mungekey --create failed: {made:?} (is munge installed?)"
        ));
    }
    let socket = munge.join("munge.socket");
    let mut d = Daemons(Vec::new());
    spawn(
        &mut d,
        "munged",
        Command::new("munged")
            .args(["--foreground", "--force"])
            .arg(format!("--socket={}", socket.display()))
            .arg(format!("--key-file={}", key.display()))
            .arg(format!("--pid-file={}", munge.join("munged.pid").display()))
            .arg(format!("--log-file={}", munge.join("munged.log").display()))
            .arg(format!("--seed-file={}", munge.join("munged.seed").display())),
        &dir.join("munged.out"),
    )?;
    wait_for("munged", 20, || {
        Command::new("munge")
            .arg("-n")
            .arg("-S")
            .arg(&socket)
            .output()
            .is_ok_and(|o| o.status.success())
    })
    .map_err(|e| format!("{e}: {}", tail(&dir.join("munged.out"))))?;
    let host = Command::new("hostname")
        .arg("-s")
        .output()
        .map_err(|e| format!("hostname: {e}"))?;
    let host = String::from_utf8_lossy(&host.stdout).trim().to_string();
    // Ports of their own, so that another Slurm on this machine is not disturbed.
    let port = 20000 + 2 * (std::process::id() % 10000);
    let conf = dir.join("slurm.conf");
    let d_ = dir.display();
    let text = format!(
        "ClusterName=caking-test\nSlurmctldHost={host}\nSlurmUser=root\nSlurmdUser=root\nSlurmctldPort={port}\n\
         SlurmdPort={}\nAuthType=auth/munge\nCredType=cred/munge\nAuthInfo=socket={}\nStateSaveLocation={d_}/state\n\
         SlurmdSpoolDir={d_}/spool\nSlurmctldPidFile={d_}/slurmctld.pid\nSlurmdPidFile={d_}/slurmd.pid\n\
         SlurmctldLogFile={d_}/slurmctld.log\nSlurmdLogFile={d_}/slurmd.log\nProctrackType=proctrack/linuxproc\n\
         TaskPlugin=task/none\nJobAcctGatherType=jobacct_gather/none\nSelectType=select/cons_tres\n\
         SelectTypeParameters=CR_Core\nReturnToService=2\nMpiDefault=none\nNodeName={host} CPUs=2 State=UNKNOWN\n\
         PartitionName=main Nodes={host} Default=YES MaxTime=INFINITE State=UP\n",
        port + 1,
        socket.display()
    );
    for sub in ["state", "spool"] {
        std::fs::create_dir_all(dir.join(sub)).map_err(|e| e.to_string())?;
    }
    std::fs::write(&conf, text).map_err(|e| e.to_string())?;
    spawn(
        &mut d,
        "slurmctld",
        Command::new("slurmctld")
            .arg("-D")
            .arg("-f")
            .arg(&conf)
            .env("SLURM_CONF", &conf),
        &dir.join("slurmctld.out"),
    )?;
    spawn(
        &mut d,
        "slurmd",
        Command::new("slurmd")
            .arg("-D")
            .arg("-f")
            .arg(&conf)
            .env("SLURM_CONF", &conf),
        &dir.join("slurmd.out"),
    )?;
    wait_for("the node (sinfo: idle)", 60, || {
        Command::new("sinfo")
            .args(["-h", "-o", "%t", "-p", "main"])
            .env("SLURM_CONF", &conf)
            .output()
            .is_ok_and(|o| String::from_utf8_lossy(&o.stdout).trim() == "idle")
    })
    .map_err(|e| {
        format!(
            "{e}:\n{}\n{}",
            tail(&dir.join("slurmctld.log")),
            tail(&dir.join("slurmd.log"))
        )
    })?;
    Ok((d, conf))
}

#[test]
fn a_campaign_on_a_local_slurm_gives_the_local_executor_s_table_bit_for_bit() {
    if std::env::var_os("CAKING_SLURM_TEST").is_none() {
        eprintln!("SKIPPED (slurm): set CAKING_SLURM_TEST=1 to run it (.ci/slurm does, as root, after installing slurm-wlm and munge)");
        return;
    }
    let dir = std::env::temp_dir().join(format!("caking-cli-slurm-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let (daemons, conf) = match start(&dir) {
        Ok(x) => x,
        Err(why) => {
            eprintln!("SKIPPED (slurm): the daemons did not start: {why}");
            return;
        }
    };
    let file = dir.join("tiny.toml");
    std::fs::write(&file, common::TINY_CAMPAIGN).unwrap();
    let campaign = |args: &[&str], out: &Path| {
        caking()
            .arg("campaign")
            .args(args)
            .arg(&file)
            .arg("--out")
            .arg(out)
            .env("SLURM_CONF", &conf)
            .output()
            .unwrap()
    };
    let local = dir.join("local");
    let o = campaign(&["run", "--quiet", "--jobs", "2"], &local);
    assert!(o.status.success(), "{}", text(&o));

    let on_slurm = dir.join("slurm");
    let args = [
        "run",
        "--executor",
        "slurm",
        "--partition",
        "main",
        "--time",
        "10",
        "--cpus-per-task",
        "1",
    ];
    let o = campaign(&args, &on_slurm);
    assert!(
        o.status.success() && text(&o).contains("submitted Slurm job"),
        "{}",
        text(&o)
    );
    let t = Instant::now();
    loop {
        let o = campaign(&["status"], &on_slurm);
        let s = text(&o);
        if s.contains(": 4 complete") {
            break;
        }
        assert!(
            !s.contains("failed"),
            "a Slurm task failed:\n{s}\n{}",
            tail(&on_slurm.join("slurm/task-0.log"))
        );
        assert!(
            t.elapsed() < Duration::from_secs(300),
            "the job array did not complete:\n{s}\n{}",
            tail(&dir.join("slurmctld.log"))
        );
        std::thread::sleep(Duration::from_millis(500));
    }
    // Four array tasks wrote their logs.
    for k in 0..4 {
        assert!(on_slurm.join(format!("slurm/task-{k}.log")).is_file(), "task {k}");
    }
    let o = campaign(&["collect"], &on_slurm);
    assert!(o.status.success(), "{}", text(&o));
    for f in ["results.csv", "points.csv"] {
        let (a, b) = (
            std::fs::read(local.join(f)).unwrap(),
            std::fs::read(on_slurm.join(f)).unwrap(),
        );
        assert_eq!(String::from_utf8_lossy(&a), String::from_utf8_lossy(&b), "{f}");
    }
    // Everything is complete: a second submission has nothing to do.
    let o = campaign(&args, &on_slurm);
    assert!(
        o.status.success() && text(&o).contains("nothing to submit"),
        "{}",
        text(&o)
    );
    drop(daemons);
    eprintln!("slurm: 4 array tasks, tables equal to the local executor's");
    std::fs::remove_dir_all(&dir).unwrap();
}
