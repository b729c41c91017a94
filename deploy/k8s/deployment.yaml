# The planner: vsplan-server replicas behind the Service (service.yaml). Each
# pod plans on its own worker processes; plans are stateless CPU work, so the
# fleet scales by replicas (hpa.yaml). Non-root, read-only root filesystem
# (the server writes nothing; /tmp is an emptyDir for the libraries that
# want one), no privilege escalation, all capabilities dropped.
#
# Requests and limits, measured: a server with 2 workers idles at ~57 MB RSS
# (server 19 MB, workers 15-23 MB each) and a plan costs 10-100 ms of one
# core; the limit leaves room for the per-worker memory cap of the server's
# hardening flags.
apiVersion: apps/v1
kind: Deployment
metadata:
  name: vsplan
  labels: {app.kubernetes.io/name: vsplan, app.kubernetes.io/component: planner}
spec:
  replicas: 2
  selector:
    matchLabels: {app.kubernetes.io/name: vsplan, app.kubernetes.io/component: planner}
  template:
    metadata:
      labels: {app.kubernetes.io/name: vsplan, app.kubernetes.io/component: planner}
    spec:
      securityContext:
        runAsNonRoot: true
        runAsUser: 10001
        runAsGroup: 10001
        seccompProfile: {type: RuntimeDefault}
      terminationGracePeriodSeconds: 30
      containers:
        - name: vsplan-server
          image: vsplan:0.1.0
          imagePullPolicy: IfNotPresent
          ports:
            - {name: http, containerPort: 8080}
          env:
            - {name: VSPLAN_HOST, value: "0.0.0.0"}
            - {name: VSPLAN_PORT, value: "8080"}
            - {name: VSPLAN_WORKERS, value: "2"}
            - {name: CYCLONEDDS_URI, value: "file:///etc/vsplan/dds/cyclonedds.xml"}
          resources:
            requests: {cpu: 500m, memory: 128Mi}
            limits: {cpu: "2", memory: 1Gi}
          securityContext:
            allowPrivilegeEscalation: false
            readOnlyRootFilesystem: true
            capabilities: {drop: [ALL]}
          livenessProbe:
            httpGet: {path: /healthz, port: http}
            periodSeconds: 10
            timeoutSeconds: 2
            failureThreshold: 3
          readinessProbe:
            httpGet: {path: /readyz, port: http}
            periodSeconds: 5
            timeoutSeconds: 2
            failureThreshold: 2
          volumeMounts:
            - {name: dds, mountPath: /etc/vsplan/dds, readOnly: true}
            - {name: tmp, mountPath: /tmp}
      volumes:
        - name: dds
          configMap: {name: vsplan-dds}
        - name: tmp
          emptyDir: {medium: Memory, sizeLimit: 16Mi}
