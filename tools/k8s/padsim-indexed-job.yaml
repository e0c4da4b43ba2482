# A padsim batch as a Kubernetes indexed Job: one pod per shard. Kubernetes gives each pod its
# completion index (0 … completions-1) as JOB_COMPLETION_INDEX; `--shard-count` must equal
# `completions`. Every pod writes its shard to /out/shard-<index> on a volume all pods share.
#
#   kubectl apply -f tools/k8s/padsim-indexed-job.yaml
#   kubectl wait --for=condition=complete --timeout=24h job/padsim-batch
#   kubectl apply -f tools/k8s/padsim-merge-job.yaml
#
# The image is one you build: any image with the padsim binary on PATH and the scenario files
# under /scenarios (e.g. a Debian image with target/release/padsim copied in). A pod that fails
# is retried once (backoffLimitPerIndex); its shard keeps the runs it had finished.
apiVersion: batch/v1
kind: Job
metadata:
  name: padsim-batch
spec:
  completionMode: Indexed
  completions: 4
  parallelism: 4
  backoffLimitPerIndex: 1
  template:
    spec:
      restartPolicy: Never
      containers:
        - name: padsim
          image: padsim:latest
          command: ["padsim"]
          args: ["batch", "/scenarios/sweep-mit-gain.toml", "-o", "/out/shard-$(JOB_COMPLETION_INDEX)", "--shard-count", "4", "-j", "2", "--quiet"]
          env:
            - name: JOB_COMPLETION_INDEX
              valueFrom:
                fieldRef:
                  fieldPath: metadata.annotations['batch.kubernetes.io/job-completion-index']
          resources:
            requests:
              cpu: "2"
              memory: 1Gi
          volumeMounts:
            - name: out
              mountPath: /out
      volumes:
        - name: out
          persistentVolumeClaim:
            claimName: padsim-out   # ReadWriteMany, shared by every pod
