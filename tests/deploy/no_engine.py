"""deploy/run.sh and deploy/build-image.sh with no container engine: --help works, and the error names what was
tried and how to install one. A PATH is built with the basic tools only (and, when this machine has one, a
docker client that reaches no engine)."""
import os
import shutil
import subprocess
import sys
import tempfile

SOURCE = os.environ["DTRRT_SOURCE_DIR"]
TOOLS = ["bash", "env", "dirname", "basename", "cat", "grep", "sed", "id", "uname", "readlink", "realpath",
         "mkdir", "tr", "printf", "ls", "head", "tail", "cut", "awk", "sort", "rm", "timeout"]


def run(path_dir, *args):
    env = dict(os.environ, PATH=path_dir)
    env.pop("DTRRT_ENGINE", None)
    return subprocess.run(["bash", *args], capture_output=True, text=True, env=env, cwd=SOURCE, timeout=60)


def main():
    bin_dir = tempfile.mkdtemp(prefix="dtrrt-noengine-")
    try:
        for tool in TOOLS:
            found = shutil.which(tool)
            if found:
                os.symlink(found, os.path.join(bin_dir, tool))
        docker = shutil.which("docker")
        with_client = docker is not None and subprocess.run([docker, "info"], capture_output=True,
                                                            timeout=30).returncode != 0
        if with_client:  # a client with no daemon behind it, as on this project's machines
            os.symlink(docker, os.path.join(bin_dir, "docker"))
        helped = run(bin_dir, "deploy/run.sh", "--help")
        assert helped.returncode == 0 and "Usage" in helped.stdout, helped.stdout + helped.stderr
        helped = run(bin_dir, "deploy/build-image.sh", "--help")
        assert helped.returncode == 0 and "sage" in helped.stdout + helped.stderr, helped.stdout + helped.stderr
        for script in (["deploy/run.sh", "demo"], ["deploy/build-image.sh"]):
            r = run(bin_dir, *script)
            text = r.stdout + r.stderr
            print(f"{' '.join(script)}: exit {r.returncode}\n{text}")
            assert r.returncode != 0, f"{script} succeeded with no engine"
            assert "no container engine found" in text and "podman" in text, text
            assert "apt-get install podman" in text, "the error does not say how to install one"
            if with_client:
                assert "docker" in text, "the docker client without an engine is not named"
    finally:
        shutil.rmtree(bin_dir, ignore_errors=True)


if __name__ == "__main__":
    sys.exit(main())
